"""Walking routes that keep clear of tree trunks: A* on a clearance grid, then shortcuts.

Every point of a returned polyline (not only its vertices) is at least `clearance` from every trunk's
surface, because shortcuts are accepted only when the whole segment is checked free.
"""

import heapq
from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass(frozen=True)
class RouteConfig:
    clearance: float = 0.8     # m from a trunk's surface to the person's root
    resolution: float = 0.1    # m, planning grid cell
    area_margin: float = 1.0   # m kept inside the world's ground extent

    def validate(self):
        for name in ("clearance", "resolution"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RouteConfig.{name} must be > 0, got {getattr(self, name)}")
        if not self.area_margin >= 0:
            raise ValueError(f"RouteConfig.area_margin must be >= 0, got {self.area_margin}")


def trunk_clearance(points, trunks):
    """Distance (N,) of points (N, 2) to the nearest trunk surface (inf without trunks)."""
    points = np.atleast_2d(np.asarray(points, dtype=np.float64))
    if len(trunks) == 0:
        return np.full(len(points), np.inf)
    distance = np.linalg.norm(points[:, None, :] - trunks[None, :, :2], axis=2) - trunks[None, :, 2]
    return distance.min(axis=1)


class RoutePlanner:
    def __init__(self, world, config=RouteConfig()):
        config.validate()
        self.config = config
        self.trunks = np.asarray(world.trunks, dtype=np.float64)
        half = np.array([world.ground.size_x, world.ground.size_y]) / 2.0 - config.area_margin
        if np.any(half <= 0):
            raise ValueError("RouteConfig.area_margin leaves no walkable ground")
        self.lower, self.upper = -half, half
        self.shape = tuple(np.floor((self.upper - self.lower) / config.resolution).astype(int) + 1)
        self.free = self._free_cells(config.clearance + config.resolution)

    def _free_cells(self, clearance):
        """Grid of cells whose centre is at least `clearance` from every trunk, each trunk drawn in its own box.

        Cells keep one extra cell of clearance (the caller's), so that steps between neighbours stay clear too.
        """
        free = np.ones(self.shape, dtype=bool)
        resolution = self.config.resolution
        for x, y, radius, _ in self.trunks:
            reach = radius + clearance
            low = np.maximum(np.floor((np.array([x, y]) - reach - self.lower) / resolution).astype(int), 0)
            high = np.minimum(np.ceil((np.array([x, y]) + reach - self.lower) / resolution).astype(int) + 1,
                              self.shape)
            if np.any(high <= low):
                continue
            cx = np.arange(low[0], high[0]) * resolution + self.lower[0]
            cy = np.arange(low[1], high[1]) * resolution + self.lower[1]
            inside = np.hypot(cx[:, None] - x, cy[None, :] - y) - radius < clearance
            free[low[0]:high[0], low[1]:high[1]] &= ~inside
        return free

    def _trunks_near(self, lower, upper):
        """The trunks that can come within the clearance of the box [lower, upper]."""
        if len(self.trunks) == 0:
            return self.trunks
        reach = self.trunks[:, 2:3] + self.config.clearance
        near = np.all((self.trunks[:, :2] + reach >= lower) & (self.trunks[:, :2] - reach <= upper), axis=1)
        return self.trunks[near]

    def is_free(self, point):
        point = np.asarray(point, dtype=np.float64)
        inside = np.all(point >= self.lower) and np.all(point <= self.upper)
        return bool(inside and trunk_clearance(point, self._trunks_near(point, point))[0] >= self.config.clearance)

    def segment_is_free(self, a, b):
        a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
        steps = max(2, int(np.ceil(np.linalg.norm(b - a) / (0.25 * self.config.resolution))) + 1)
        samples = a + np.linspace(0.0, 1.0, steps)[:, None] * (b - a)
        inside = np.all((samples >= self.lower) & (samples <= self.upper))
        trunks = self._trunks_near(np.minimum(a, b), np.maximum(a, b))
        return bool(inside and trunk_clearance(samples, trunks).min() >= self.config.clearance)

    def random_reachable_point(self, rng, start):
        """A random free point that a route from start can reach (in the same free region of the grid)."""
        regions, _ = ndimage.label(self.free, structure=np.ones((3, 3)))
        region = regions[self._cell(np.asarray(start, dtype=np.float64))]
        cells = np.argwhere(regions == region)
        return cells[rng.integers(len(cells))] * self.config.resolution + self.lower

    def plan(self, start, goal):
        """A free polyline (K, 2) from start to goal; ValueError if either is blocked or unreachable."""
        start, goal = np.asarray(start, dtype=np.float64), np.asarray(goal, dtype=np.float64)
        for name, point in (("start", start), ("goal", goal)):
            if not self.is_free(point):
                raise ValueError(f"route {name} {point} is within the clearance of a trunk or off the ground")
        if self.segment_is_free(start, goal):
            return np.vstack([start, goal])
        cells = self._astar(self._cell(start), self._cell(goal))
        points = [start] + [np.asarray(c) * self.config.resolution + self.lower for c in cells[1:-1]] + [goal]
        return self._shortcut(points)

    def _cell(self, point):
        cell = tuple(np.clip(np.rint((point - self.lower) / self.config.resolution).astype(int), 0,
                             np.array(self.shape) - 1))
        if not self.free[cell]:
            # The nearest grid centre may be blocked although the point is free: use a free neighbour.
            near = range(-3, 4)
            neighbours = sorted(((cell[0] + dx, cell[1] + dy) for dx in near for dy in near),
                                key=lambda c: (c[0] - cell[0]) ** 2 + (c[1] - cell[1]) ** 2)
            neighbours = [c for c in neighbours if 0 <= c[0] < self.shape[0] and 0 <= c[1] < self.shape[1]
                          and self.free[c]]
            if not neighbours:
                raise ValueError(f"no free grid cell near {point}")
            cell = neighbours[0]
        return cell

    def _astar(self, start, goal):
        moves = [(dx, dy, np.hypot(dx, dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if dx or dy]
        cost = {start: 0.0}
        parent = {start: None}
        queue = [(np.hypot(goal[0] - start[0], goal[1] - start[1]), start)]
        while queue:
            _, cell = heapq.heappop(queue)
            if cell == goal:
                path = []
                while cell is not None:
                    path.append(cell)
                    cell = parent[cell]
                return path[::-1]
            for dx, dy, step in moves:
                nxt = (cell[0] + dx, cell[1] + dy)
                if not (0 <= nxt[0] < self.shape[0] and 0 <= nxt[1] < self.shape[1]) or not self.free[nxt]:
                    continue
                new_cost = cost[cell] + step
                if new_cost < cost.get(nxt, np.inf):
                    cost[nxt], parent[nxt] = new_cost, cell
                    heapq.heappush(queue, (new_cost + np.hypot(goal[0] - nxt[0], goal[1] - nxt[1]), nxt))
        raise ValueError("the goal cannot be reached without passing a trunk")

    def _shortcut(self, points):
        """Greedy: from each kept point jump to the farthest point still in free line of sight."""
        kept, i = [points[0]], 0
        while i < len(points) - 1:
            j = len(points) - 1
            while j > i and not self.segment_is_free(points[i], points[j]):
                j -= 1
            if j == i:
                raise ValueError(f"no free step from {points[i]} along the planned cells")
            kept.append(points[j])
            i = j
        return np.array(kept)
