"""Triangle meshes of the world's primitives (trunks, canopies, ground) with normals and colours."""

import functools
from dataclasses import dataclass

import numpy as np

TRUNK_BARK = np.array([0.36, 0.25, 0.16])
CANOPY_LEAVES = np.array([0.20, 0.42, 0.16])


@dataclass(frozen=True)
class Mesh:
    positions: np.ndarray   # (N, 3) float32, world (m)
    normals: np.ndarray     # (N, 3) float32, unit
    colors: np.ndarray      # (N, 3) float32 in [0, 1]
    faces: np.ndarray       # (M, 3) int32 vertex indices

    @classmethod
    def empty(cls):
        return cls(np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32), np.zeros((0, 3), np.float32),
                   np.zeros((0, 3), np.int32))

    def interleaved(self):
        """(N, 9) float32 rows position, normal, colour: the vertex buffer layout of the shaders."""
        return np.hstack([self.positions, self.normals, self.colors]).astype(np.float32)


def concatenate(meshes):
    meshes = [m for m in meshes if len(m.faces)]
    if not meshes:
        return Mesh.empty()
    offsets = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
    return Mesh(np.vstack([m.positions for m in meshes]).astype(np.float32),
                np.vstack([m.normals for m in meshes]).astype(np.float32),
                np.vstack([m.colors for m in meshes]).astype(np.float32),
                np.vstack([m.faces + o for m, o in zip(meshes, offsets)]).astype(np.int32))


def _uniform(positions, normals, color, faces):
    colors = np.broadcast_to(np.asarray(color, np.float32), positions.shape)
    return Mesh(positions.astype(np.float32), normals.astype(np.float32), colors.astype(np.float32),
                np.asarray(faces, np.int32))


def cylinder(x, y, radius, height, color, segments):
    """A vertical cylinder from z = 0 to height with a top cap.

    Faces wind counter-clockwise seen from outside. The side is the inscribed polygon of `segments`
    sides (its depth is within radius * (1 - cos(pi / segments)) of the true cylinder's) with radial
    normals for smooth shading.
    """
    angles = 2.0 * np.pi * np.arange(segments) / segments
    ring = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(segments)])
    centre = np.array([x, y, 0.0])
    bottom, top = centre + radius * ring, centre + radius * ring + [0.0, 0.0, height]
    i = np.arange(segments)
    j = (i + 1) % segments
    side_faces = np.vstack([np.column_stack([i, j, segments + i]), np.column_stack([j, segments + j, segments + i])])
    side = _uniform(np.vstack([bottom, top]), np.vstack([ring, ring]), color, side_faces)
    cap_positions = np.vstack([top, centre + [0.0, 0.0, height]])
    cap_faces = np.column_stack([i, j, np.full(segments, segments)])
    cap = _uniform(cap_positions, np.tile([0.0, 0.0, 1.0], (segments + 1, 1)), color, cap_faces)
    return concatenate([side, cap])


@functools.lru_cache(maxsize=None)
def _icosphere(subdivisions):
    """Unit sphere vertices and faces (counter-clockwise seen from outside) by subdividing an
    icosahedron (read-only, cached)."""
    t = (1.0 + 5.0 ** 0.5) / 2.0
    vertices = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
                [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    faces = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
             [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
             [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    vertices = [np.array(v, dtype=np.float64) / np.linalg.norm(v) for v in vertices]
    for _ in range(subdivisions):
        midpoint_index = {}

        def midpoint(a, b):
            key = (min(a, b), max(a, b))
            if key not in midpoint_index:
                m = vertices[a] + vertices[b]
                vertices.append(m / np.linalg.norm(m))
                midpoint_index[key] = len(vertices) - 1
            return midpoint_index[key]

        refined = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            refined += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = refined
    vertices, faces = np.array(vertices), np.array(faces, dtype=np.int32)
    vertices.setflags(write=False)
    faces.setflags(write=False)
    return vertices, faces


def sphere(centre, radius, subdivisions, colors):
    """An icosphere; colors (V, 3) per vertex of the finest sphere used, of which a coarser sphere
    takes the first rows (subdivision appends vertices, so every level shares its parent's)."""
    unit, faces = _icosphere(subdivisions)
    return Mesh((np.asarray(centre) + radius * unit).astype(np.float32), unit.astype(np.float32),
                np.asarray(colors[:len(unit)], np.float32), faces)


def cylinder_sagitta(radius, segments):
    """Largest distance between a cylinder and its inscribed polygon of `segments` sides."""
    return radius * (1.0 - np.cos(np.pi / segments))


def sphere_sagitta(radius, subdivisions):
    """Largest distance between a sphere and its icosphere: the depth of the deepest face plane."""
    unit, faces = _icosphere(subdivisions)
    corners = unit[faces]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    plane_distance = np.abs(np.einsum("ij,ij->i", normals, corners[:, 0]))
    return radius * (1.0 - plane_distance.min())


@dataclass(frozen=True)
class LodScene:
    """The static world as one mesh holding every object at LOD_LEVELS levels of detail.

    The index buffer is grouped by level and, within a level, by object, so that the visible objects
    of one level are few contiguous ranges. Level 0 is the finest.
    """
    mesh: Mesh
    centres: np.ndarray      # (K, 3) bounding-sphere centres of the objects
    radii: np.ndarray        # (K,) bounding-sphere radii
    errors: np.ndarray       # (K, LOD_LEVELS) geometric error of each level (m), non-decreasing
    first_index: np.ndarray  # (K, LOD_LEVELS) first index (into faces.ravel()) of each object's level
    index_count: np.ndarray  # (K, LOD_LEVELS) number of indices

    @property
    def object_count(self):
        return len(self.radii)


LOD_LEVELS = 4


def world_scene(world, cylinder_segments=64, sphere_subdivisions=2, seed=0):
    """Every trunk and canopy of a World at LOD_LEVELS levels: cylinders halve their segments per level
    (at least 6), icospheres lose one subdivision (down to 0). Colours vary per object by seed."""
    rng = np.random.default_rng(seed)
    levels = []   # per object: [(Mesh, error) per level]
    centres, radii = [], []
    for x, y, radius, height in world.trunks:
        color = TRUNK_BARK * rng.uniform(0.8, 1.15)
        segments = [max(6, cylinder_segments >> level) for level in range(LOD_LEVELS)]
        levels.append([(cylinder(x, y, radius, height, color, n), cylinder_sagitta(radius, n)) for n in segments])
        centres.append((x, y, 0.5 * height))
        radii.append(np.hypot(radius, 0.5 * height))
    finest_sphere_vertices = len(_icosphere(sphere_subdivisions)[0])
    for x, y, z, radius in world.canopies:
        base = CANOPY_LEAVES * rng.uniform(0.8, 1.2, size=3)
        colors = np.clip(base * rng.uniform(0.8, 1.2, size=(finest_sphere_vertices, 1)), 0.0, 1.0)
        subdivisions = [max(0, sphere_subdivisions - level) for level in range(LOD_LEVELS)]
        levels.append([(sphere((x, y, z), radius, s, colors), sphere_sagitta(radius, s)) for s in subdivisions])
        centres.append((x, y, z))
        radii.append(radius)

    parts = []
    first_index = np.zeros((len(levels), LOD_LEVELS), np.int64)
    index_count = np.zeros((len(levels), LOD_LEVELS), np.int64)
    cursor = 0
    for level in range(LOD_LEVELS):
        for k, object_levels in enumerate(levels):
            mesh = object_levels[level][0]
            parts.append(mesh)
            first_index[k, level], index_count[k, level] = cursor, 3 * len(mesh.faces)
            cursor += 3 * len(mesh.faces)
    errors = np.array([[error for _, error in object_levels] for object_levels in levels]).reshape(-1, LOD_LEVELS)
    return LodScene(concatenate(parts), np.array(centres, np.float64).reshape(-1, 3), np.array(radii, np.float64),
                    np.maximum.accumulate(errors, axis=1), first_index, index_count)


def ground_quad(centre_xy, half_extent, z=0.0):
    """A square of the flat ground plane at height z (normals up; the shader paints its checker)."""
    cx, cy = centre_xy
    corners = np.array([[cx - half_extent, cy - half_extent, z], [cx + half_extent, cy - half_extent, z],
                        [cx + half_extent, cy + half_extent, z], [cx - half_extent, cy + half_extent, z]])
    return _uniform(corners, np.tile([0.0, 0.0, 1.0], (4, 1)), (1.0, 1.0, 1.0), [[0, 1, 2], [0, 2, 3]])


class VertexNormals:
    """Area-weighted unit vertex normals of a mesh topology (zero-area neighbourhoods get +z).

    The vertex-face incidence is a sparse matrix built once, so that a posed body's normals cost one
    sparse product per frame.
    """

    def __init__(self, faces, vertex_count):
        from scipy.sparse import csr_matrix

        self.faces = np.asarray(faces)
        corners = self.faces.ravel()
        owners = np.repeat(np.arange(len(self.faces)), 3)
        self.incidence = csr_matrix((np.ones(len(corners), np.float32), (corners, owners)),
                                    shape=(vertex_count, len(self.faces)))

    def __call__(self, vertices):
        v = np.asarray(vertices, dtype=np.float32)
        a, b, c = v[self.faces[:, 0]], v[self.faces[:, 1]], v[self.faces[:, 2]]
        normals = self.incidence @ np.cross(b - a, c - a)   # face normals are area-weighted already
        length = np.linalg.norm(normals, axis=1, keepdims=True)
        unit = np.where(length > 1e-12, normals / np.maximum(length, 1e-12), np.float32([0.0, 0.0, 1.0]))
        return unit.astype(np.float32)


def closed_mesh_winding(vertices, faces):
    """'ccw' or 'cw' (how faces wind seen from outside) for a closed, consistently wound mesh, whose
    back faces may then be culled; None for an open or inconsistently wound one (drawn two-sided)."""
    f = np.asarray(faces, dtype=np.int64)
    n = int(f.max()) + 1
    directed = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    codes = np.sort(directed[:, 0] * n + directed[:, 1])
    reverse = directed[:, 1] * n + directed[:, 0]
    # Closed and consistent: every directed edge occurs once and its reverse occurs too.
    if np.any(codes[1:] == codes[:-1]):
        return None
    found = np.searchsorted(codes, reverse)
    if np.any(found >= len(codes)) or np.any(codes[np.minimum(found, len(codes) - 1)] != reverse):
        return None
    v = np.asarray(vertices, dtype=np.float64)
    signed_volume = np.einsum("ij,ij->", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]]))
    return "ccw" if signed_volume > 0 else "cw"
