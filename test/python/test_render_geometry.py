"""Pure-numpy parts of the renderer: projection, culling, levels of detail, meshes (no GL needed)."""

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera
from active_hpe.render import geometry
from active_hpe.render.projection import (invert_transform, optical_projection, spheres_in_view,
                                          sun_clip_from_world, validate_pose)
from active_hpe.render.renderer import _merge_ranges
from active_hpe.world import World

CAMERA = PinholeCamera(width=640, height=480, fx=385.0, fy=390.0, cx=321.0, cy=238.0)


def test_optical_projection_lands_on_the_pinhole_pixels():
    rng = np.random.default_rng(0)
    points = np.column_stack([rng.uniform(-3, 3, 200), rng.uniform(-2, 2, 200), rng.uniform(0.5, 20, 200)])
    clip = np.column_stack([points, np.ones(len(points))]) @ optical_projection(CAMERA, 0.1, 50.0).T
    ndc = clip[:, :3] / clip[:, 3:]
    # OpenGL window coordinates (pixel centres at +0.5; framebuffer row v = image row v) to pixels.
    u = (ndc[:, 0] + 1) / 2 * CAMERA.width - 0.5
    v = (ndc[:, 1] + 1) / 2 * CAMERA.height - 0.5
    np.testing.assert_allclose(np.column_stack([u, v]), CAMERA.project(points), atol=1e-9)
    window_depth = (ndc[:, 2] + 1) / 2
    assert np.all(np.diff(window_depth[np.argsort(points[:, 2])]) > 0)   # depth order kept


def test_near_and_far_map_to_the_clip_range():
    P = optical_projection(CAMERA, 0.1, 50.0)
    for z, expected in ((0.1, -1.0), (50.0, 1.0)):
        clip = P @ [0.0, 0.0, z, 1.0]
        assert clip[2] / clip[3] == pytest.approx(expected)
    with pytest.raises(ValueError):
        optical_projection(CAMERA, 1.0, 1.0)


def test_sphere_culling_matches_brute_force():
    rng = np.random.default_rng(1)
    centres = np.column_stack([rng.uniform(-30, 30, 400), rng.uniform(-30, 30, 400), rng.uniform(-10, 40, 400)])
    radii = rng.uniform(0.1, 3.0, 400)
    culled = spheres_in_view(CAMERA, 0.1, 30.0, centres, radii)
    # Brute force: sample each sphere densely; it is in view if a sample projects inside the image
    # between near and far. Culling may keep a sphere that only touches a corner region (it is
    # conservative) but must never drop a visible one.
    directions = rng.normal(size=(4000, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    for centre, radius, kept in zip(centres, radii, culled):
        samples = centre + radius * directions * rng.uniform(0, 1, (len(directions), 1)) ** (1 / 3)
        depth_ok = (samples[:, 2] > 0.1) & (samples[:, 2] < 30.0)
        visible = np.any(depth_ok & CAMERA.contains(CAMERA.project(samples)))
        if visible:
            assert kept
    far_away = spheres_in_view(CAMERA, 0.1, 30.0, [[0, 0, -5.0], [100.0, 0, 10.0], [0, 0, 40.0]], [1.0, 1.0, 1.0])
    assert not far_away.any()


def test_merge_ranges_joins_contiguous_ranges_only():
    first = np.array([30, 0, 10, 50])
    count = np.array([20, 10, 5, 5])
    assert _merge_ranges(first, count) == [(0, 15), (30, 25)]


def test_sagitta_formulas_bound_the_tessellation():
    assert geometry.cylinder_sagitta(0.3, 64) == pytest.approx(0.3 * (1 - np.cos(np.pi / 64)))
    for subdivisions in range(4):
        unit, faces = geometry._icosphere(subdivisions)
        # The centroid of every face is at most the sagitta inside the unit sphere.
        depth = 1.0 - np.linalg.norm(unit[faces].mean(axis=1), axis=1)
        assert depth.max() <= geometry.sphere_sagitta(1.0, subdivisions) + 1e-12
    assert geometry.sphere_sagitta(1.0, 3) < geometry.sphere_sagitta(1.0, 2) < geometry.sphere_sagitta(1.0, 1)


def test_world_scene_levels_are_consistent():
    world = World.from_trunks([(0, 0, 0.3, 5.0), (3, 1, 0.2, 4.0)], canopies=[(0, 0, 5.0, 1.5)])
    scene = geometry.world_scene(world, cylinder_segments=64, sphere_subdivisions=3)
    assert scene.object_count == 3
    faces = scene.mesh.faces.ravel()
    for k in range(scene.object_count):
        for level in range(geometry.LOD_LEVELS):
            indices = faces[scene.first_index[k, level]:scene.first_index[k, level] + scene.index_count[k, level]]
            points = scene.mesh.positions[indices]
            # Every level of an object lies within its bounding sphere.
            assert np.all(np.linalg.norm(points - scene.centres[k], axis=1) <= scene.radii[k] + 1e-5)
    assert np.all(np.diff(scene.errors, axis=1) >= 0)
    assert np.all(np.diff(scene.index_count, axis=1) <= 0)          # coarser = fewer triangles
    # Levels are grouped: all objects of level 0 come before any of level 1.
    assert scene.first_index[:, 0].max() < scene.first_index[:, 1].min()


def test_vertex_normals_of_a_sphere_point_outwards():
    unit, faces = geometry._icosphere(2)
    normals = geometry.VertexNormals(faces, len(unit))(2.0 * unit + [1.0, 2.0, 3.0])
    assert np.all(np.einsum("ij,ij->i", normals, unit) > 0.99)
    # Brute force: the normalised sum of the cross products of the faces around each vertex.
    corners = unit[faces]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    for vertex in (0, 17, len(unit) - 1):
        around = face_normals[np.any(faces == vertex, axis=1)].sum(axis=0)
        np.testing.assert_allclose(normals[vertex], around / np.linalg.norm(around), atol=1e-5)
    # Orientation is outward for the counter-clockwise winding the static scene relies on for culling.
    mesh = geometry.cylinder(0.0, 0.0, 0.5, 2.0, (1, 1, 1), 16)
    corners = mesh.positions[mesh.faces]
    face_normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    outward = corners.mean(axis=1) * [1, 1, 0] + [0, 0, 1] * (corners.mean(axis=1)[:, 2:] > 1.99)
    assert np.all(np.einsum("ij,ij->i", face_normals, outward) > 0)


def test_sun_box_holds_the_casters():
    rng = np.random.default_rng(2)
    casters = rng.uniform(-5, 5, (100, 3)) + [0, 0, 5]
    light = np.array([0.3, -0.2, -1.0])
    clip = np.column_stack([casters, np.ones(100)]) @ sun_clip_from_world(light, casters, margin=0.1).T
    assert np.all(np.abs(clip[:, :3]) <= 1.0)
    # A point on the ground straight down-light of a caster shares its x, y in the sun's clip space.
    ground = casters[0] + light * (casters[0, 2] / -light[2])
    ground_clip = sun_clip_from_world(light, casters, margin=0.1) @ np.append(ground, 1.0)
    np.testing.assert_allclose(ground_clip[:2], clip[0, :2], atol=1e-9)
    assert clip[0, 2] < ground_clip[2] <= 1.0


def test_pose_validation_and_inverse():
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    T[:3, 3] = [1, 2, 3]
    np.testing.assert_allclose(invert_transform(T) @ T, np.eye(4), atol=1e-12)
    validate_pose(T)
    for bad in (np.eye(3), np.diag([1.0, 1.0, 2.0, 1.0]), np.full((4, 4), np.inf), np.diag([1.0, -1.0, 1.0, 1.0])):
        with pytest.raises(ValueError):
            validate_pose(bad)


def test_closed_mesh_winding():
    unit, faces = geometry._icosphere(2)
    assert geometry.closed_mesh_winding(unit, faces) == "ccw"
    assert geometry.closed_mesh_winding(unit + 5.0, faces[:, ::-1]) == "cw"        # any origin
    assert geometry.closed_mesh_winding(unit, faces[1:]) is None                   # a hole
    flipped = faces.copy()
    flipped[0] = flipped[0, ::-1]
    assert geometry.closed_mesh_winding(unit, flipped) is None                     # inconsistent
