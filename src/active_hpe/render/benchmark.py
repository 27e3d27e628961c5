"""Render time per frame (colour + depth + mask, read back to numpy) on a forest like the sim's.

    python3 -m active_hpe.render.benchmark [--world world.yaml] [--frames 100] [--seed 0]

Scenes: the bare ground; the forest (a generated world description, or a seeded 30 x 30 m forest of
the `dense` kind: trunks 0.15-0.3 m, one per 6 m^2, canopies on half of them); the forest plus the
person (the body of active_hpe.human, 27k triangles, moved and re-uploaded every frame), with and
without shadows. The camera circles the person at 4.5 m and 1.6 m height, as the drone does.
"""

import argparse
import time

import numpy as np

from ..camera import PinholeCamera
from ..world import World, load_world
from .renderer import Renderer


def seeded_forest(seed, size=30.0, density=1.0 / 6.0, clearing=3.0):
    rng = np.random.default_rng(seed)
    count = int(round(size * size * density))
    xy = rng.uniform(-size / 2, size / 2, (count, 2))
    radius = rng.uniform(0.15, 0.3, count)
    outside = np.linalg.norm(xy, axis=1) > clearing + radius
    xy, radius = xy[outside], radius[outside]
    height = rng.uniform(4.0, 8.0, len(radius))
    trunks = np.column_stack([xy, radius, height])
    crowned = rng.uniform(size=len(trunks)) < 0.5
    canopies = np.column_stack([xy[crowned], height[crowned], rng.uniform(1.0, 2.0, crowned.sum())])
    return World.from_trunks(trunks, canopies)


def circling_poses(frames, radius=6.0, height=1.5, target=(0.0, 0.0, 1.0)):
    poses = []
    for angle in np.linspace(0.0, 2.0 * np.pi, frames, endpoint=False):
        eye = np.array([radius * np.cos(angle), radius * np.sin(angle), height])
        forward = np.asarray(target) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = right, np.cross(forward, right), forward, eye
        poses.append(T)
    return poses


def time_frames(renderer, poses, per_frame=None):
    """Wall and CPU (all threads of this process) milliseconds per frame. On a shared machine the CPU
    time is the steadier figure: it leaves out the time other processes hold the core."""
    renderer.render(poses[0])          # first frame compiles the shaders
    wall, cpu = [], []
    for i, T in enumerate(poses):
        start_wall, start_cpu = time.perf_counter(), time.process_time()
        if per_frame is not None:
            per_frame(i)
        renderer.render(T)
        wall.append(time.perf_counter() - start_wall)
        cpu.append(time.process_time() - start_cpu)
    return 1e3 * np.array(wall), 1e3 * np.array(cpu)


def report(name, times_ms):
    wall, cpu = times_ms
    p50, p95, p99 = np.percentile(wall, [50, 95, 99])
    c50, c95 = np.percentile(cpu, [50, 95])
    print(f"{name:<36} wall median {p50:6.1f}  p95 {p95:6.1f}  p99 {p99:6.1f} ms | "
          f"cpu median {c50:6.1f}  p95 {c95:6.1f} ms  ({len(wall)} frames)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--world", help="world description YAML (default: a seeded dense forest)")
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    world = load_world(args.world) if args.world else seeded_forest(args.seed)
    poses = circling_poses(args.frames, radius=4.5, height=1.6)
    from ..human import default_body_model
    from ..human.appearance import body_colours
    from ..human.poses import GESTURES, aim_pose

    body = default_body_model()
    vertices = body.pose(0, aim_pose(body, 0, GESTURES["stand"](0.0))).vertices
    colors = body_colours(body, 0, seed=0)
    print(f"640x480, {len(world.trunks)} trunks, {len(world.canopies)} canopies; person {len(body.faces)} triangles")
    with Renderer(PinholeCamera()) as renderer:
        report("ground only", time_frames(renderer, poses))
        renderer.set_static_scene(world)
        report("forest", time_frames(renderer, poses))

        def move_person(i):
            renderer.set_mesh("person", vertices + [0.01 * i, 0.0, 0.0], body.faces, colors, mask_id=1)

        report("forest + person (uploaded per frame)", time_frames(renderer, poses, move_person))
        renderer.shadows = False
        report("forest + person, no shadows", time_frames(renderer, poses, move_person))


if __name__ == "__main__":
    main()
