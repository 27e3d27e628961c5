"""The renderer against geometry with known answers: cylinder and ground depth, masks, shadows."""

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera, look_at
from active_hpe.render import Background, Lighting, Renderer
from active_hpe.render.geometry import sphere, _icosphere
from active_hpe.world import Ground, World

# A wide view (the tests place objects for it), independent of the project's default intrinsics.
CAMERA = PinholeCamera(width=640, height=480, fx=385.0, fy=385.0, cx=319.5, cy=239.5)
TRUNK = (4.0, 0.5, 0.3, 3.0)            # x, y, radius, height: 4 m in front of the camera
CAMERA_POSITION = np.array([0.0, 0.0, 1.2])




def pixel_rays_world(T_world_camera):
    """Unit-z rays (H, W, 3) of every pixel centre in world axes (depth = ray parameter)."""
    u, v = np.meshgrid(np.arange(CAMERA.width), np.arange(CAMERA.height))
    rays_camera = np.stack([(u - CAMERA.cx) / CAMERA.fx, (v - CAMERA.cy) / CAMERA.fy, np.ones(u.shape)], axis=-1)
    return rays_camera @ T_world_camera[:3, :3].T


def analytic_cylinder_depth(T_world_camera, trunk):
    """Depth of the side of a vertical cylinder per pixel (NaN where missed) and the ray's closest
    approach to the axis relative to the radius (to leave out grazing rays)."""
    x, y, radius, height = trunk
    rays = pixel_rays_world(T_world_camera)
    origin = T_world_camera[:3, 3] - [x, y, 0.0]
    a = rays[..., 0] ** 2 + rays[..., 1] ** 2
    b = 2.0 * (origin[0] * rays[..., 0] + origin[1] * rays[..., 1])
    c = origin[0] ** 2 + origin[1] ** 2 - radius ** 2
    disc = b * b - 4 * a * c
    t = (-b - np.sqrt(np.maximum(disc, 0.0))) / (2 * a)
    z = origin[2] + t * rays[..., 2]
    hit = (disc > 0) & (t > 0) & (z > 0) & (z < height)
    closest = np.abs(origin[0] * rays[..., 1] - origin[1] * rays[..., 0]) / np.sqrt(a) / radius
    return np.where(hit, t, np.nan), closest


def interior(mask):
    """Pixels of mask whose four neighbours are in it too (off the silhouette, where a pixel may
    legitimately fall on either side)."""
    inner = np.zeros_like(mask)
    inner[1:-1, 1:-1] = (mask[1:-1, 1:-1] & mask[:-2, 1:-1] & mask[2:, 1:-1] & mask[1:-1, :-2] & mask[1:-1, 2:])
    return inner


def analytic_ground_depth(T_world_camera, ground_z=0.0):
    rays = pixel_rays_world(T_world_camera)
    with np.errstate(divide="ignore"):
        t = (ground_z - T_world_camera[2, 3]) / rays[..., 2]
    return np.where(t > 0, t, np.nan)


@pytest.fixture(scope="module")
def exact_renderer():
    with Renderer(CAMERA, lod_tolerance=0.0) as renderer:
        renderer.set_static_scene(World.from_trunks([TRUNK]))
        yield renderer


@pytest.fixture(scope="module")
def default_renderer():
    with Renderer(CAMERA) as renderer:
        renderer.set_static_scene(World.from_trunks([TRUNK]))
        yield renderer


def trunk_view():
    return look_at(CAMERA_POSITION, [TRUNK[0], 0.0, 1.5])


def test_cylinder_depth_matches_analytic_depth(exact_renderer):
    T = trunk_view()
    frame = exact_renderer.render(T)
    expected, closest = analytic_cylinder_depth(T, TRUNK)
    facing = interior(np.isfinite(expected)) & (closest < 0.8)
    assert facing.sum() > 2000                           # the trunk fills a good part of the image
    error = np.abs(frame.depth[facing] - expected[facing])
    # 64 segments of a 0.3 m trunk: the polygon is within 0.36 mm of the circle.
    assert error.max() < 2e-3
    assert np.median(error) < 5e-4
    # Pixel coverage: the trunk's silhouette is where the analytic one is, up to its border pixels.
    hit = np.isfinite(expected)
    rendered = np.abs(frame.depth - np.where(hit, expected, -1.0)) < 0.01
    assert np.sum(hit & ~rendered) < 0.03 * hit.sum()


def test_cylinder_depth_with_levels_of_detail_stays_within_tolerance(default_renderer):
    T = trunk_view()
    frame = default_renderer.render(T)
    expected, closest = analytic_cylinder_depth(T, TRUNK)
    facing = interior(np.isfinite(expected)) & (closest < 0.8)
    # Coarser polygons are inscribed: never farther than the surface, never off by more than the
    # tolerance x distance (grown by 1 / cos of the incidence, < 1 / 0.6 here).
    error = frame.depth[facing] - expected[facing]
    assert error.max() < default_renderer.lod_tolerance * expected[facing].max() / 0.6 + 1e-4
    assert error.min() > -1e-4


def test_ground_depth_matches_the_plane(exact_renderer):
    T = look_at([-3.0, -5.0, 2.0], [-8.0, -5.0, 0.0])    # looking down at open ground, away from the trunk
    frame = exact_renderer.render(T)
    expected = analytic_ground_depth(T)
    ground = np.isfinite(expected) & (expected < 50.0)
    assert ground.sum() > 0.5 * ground.size
    relative = np.abs(frame.depth[ground] - expected[ground]) / expected[ground]
    assert relative.max() < 1e-4
    assert np.all(frame.mask == 0)


def test_ground_height_from_the_world():
    with Renderer(CAMERA) as renderer:
        renderer.set_static_scene(World(ground=Ground(z=-0.5)))
        T = look_at([0.0, 0.0, 2.0], [3.0, 0.0, 0.0])
        frame = renderer.render(T)
    expected = analytic_ground_depth(T, ground_z=-0.5)
    ground = np.isfinite(expected) & (expected < 50.0)
    np.testing.assert_allclose(frame.depth[ground], expected[ground], rtol=1e-4)


def test_sky_has_no_depth(exact_renderer):
    frame = exact_renderer.render(look_at([0.0, -5.0, 1.0], [0.1, -5.0, 10.0]))  # (almost) straight up
    assert np.all(frame.depth == 0.0)
    assert np.all(frame.mask == 0)
    sky = frame.color.reshape(-1, 3).mean(axis=0)
    assert sky[2] > sky[0]                              # blue sky


def test_depth_is_cut_at_the_far_plane():
    with Renderer(CAMERA, far=8.0) as renderer:
        T = look_at([0.0, 0.0, 2.0], [10.0, 0.0, 1.0])
        frame = renderer.render(T)
    expected = analytic_ground_depth(T)
    assert frame.depth.max() <= 8.0
    near_ground = np.isfinite(expected) & (expected < 7.9)
    far_ground = np.isfinite(expected) & (expected > 8.1)
    assert np.all(frame.depth[near_ground] > 0) and np.all(frame.depth[far_ground] == 0)


def ball(centre, radius, color=(0.8, 0.2, 0.2)):
    mesh = sphere(centre, radius, 3, np.tile(color, (len(_icosphere(3)[0]), 1)))
    return mesh.positions, mesh.faces, mesh.colors


def test_mask_ids_and_occlusion(exact_renderer):
    T = trunk_view()
    try:
        exact_renderer.set_mesh("left", *ball([3.0, 2.0, 1.2], 0.4), mask_id=7)
        exact_renderer.set_mesh("behind", *ball([8.0, 1.0, 1.5], 0.3), mask_id=9)   # hidden by the trunk
        frame = exact_renderer.render(T)
        assert set(np.unique(frame.mask)) == {0, 7}
        # The ball's pixels are those whose ray passes within the sphere's angular radius.
        centre = (np.linalg.inv(T) @ [3.0, 2.0, 1.2, 1.0])[:3]
        rays = pixel_rays_world(np.eye(4))
        rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
        angle = np.arccos(np.clip(rays @ (centre / np.linalg.norm(centre)), -1.0, 1.0))
        radius_angle, pixel_angle = np.arcsin(0.4 / np.linalg.norm(centre)), 1.0 / CAMERA.fx
        assert np.all(angle[frame.mask == 7] < radius_angle + 1.5 * pixel_angle)
        assert np.all(frame.mask[angle < radius_angle - 1.5 * pixel_angle] == 7)
        # Along the ray through its centre, the ball's front is |c| - r away.
        u, v = np.rint(CAMERA.project(centre)[0]).astype(int)
        expected_depth = (np.linalg.norm(centre) - 0.4) * centre[2] / np.linalg.norm(centre)
        assert frame.depth[v, u] == pytest.approx(expected_depth, abs=0.005)
        # Visible once the occluder is gone from its line of sight: move it beside the trunk.
        exact_renderer.set_mesh("behind", *ball([8.0, -1.5, 1.5], 0.3), mask_id=9)
        assert 9 in exact_renderer.render(T).mask
        exact_renderer.remove_mesh("left")
        exact_renderer.remove_mesh("unknown")             # ignored
        assert 7 not in exact_renderer.render(T).mask
    finally:
        exact_renderer.remove_mesh("left")
        exact_renderer.remove_mesh("behind")


def test_rendering_is_deterministic():
    world = World.from_trunks([TRUNK, (6.0, -2.0, 0.2, 5.0)], canopies=[(6.0, -2.0, 5.0, 1.5)])
    T = trunk_view()
    frames = []
    for _ in range(2):
        with Renderer(CAMERA) as renderer:
            renderer.set_static_scene(world)
            renderer.set_mesh("ball", *ball([3.0, -1.0, 1.0], 0.3), mask_id=3)
            frames.append(renderer.render(T))
            frames.append(renderer.render(T))
    for frame in frames[1:]:
        np.testing.assert_array_equal(frame.color, frames[0].color)
        np.testing.assert_array_equal(frame.depth, frames[0].depth)
        np.testing.assert_array_equal(frame.mask, frames[0].mask)


def mean_brightness(color, row, col, half=3):
    return color[row - half:row + half + 1, col - half:col + half + 1].astype(float).mean()


def ground_pixel(T, point):
    uv = CAMERA.project((np.linalg.inv(T) @ np.append(point, 1.0))[:3])[0]
    return int(round(uv[1])), int(round(uv[0]))


def test_trunk_and_mesh_cast_shadows_where_the_sun_says():
    sun = np.array([1.0, 0.0, -1.0])                          # travelling towards +x, 45 deg down
    T = look_at([0.0, -6.0, 4.0], [2.0, 0.0, 0.0])
    with Renderer(CAMERA, light_direction=sun) as renderer:
        renderer.set_static_scene(World.from_trunks([(0.0, 0.0, 0.3, 3.0)]))
        renderer.set_mesh("ball", *ball([0.0, 3.0, 1.0], 0.4), mask_id=1)
        frame = renderer.render(T)
        # The trunk's shadow runs 3 m along +x from its foot; the ball's falls 1 m along +x below it.
        in_trunk_shadow = mean_brightness(frame.color, *ground_pixel(T, [1.5, 0.0, 0.0]))
        in_ball_shadow = mean_brightness(frame.color, *ground_pixel(T, [1.0, 3.0, 0.0]))
        lit = [mean_brightness(frame.color, *ground_pixel(T, p)) for p in ([-1.5, 0.0, 0.0], [1.0, 1.5, 0.0])]
        assert in_trunk_shadow < 0.8 * min(lit)
        assert in_ball_shadow < 0.8 * min(lit)
        renderer.shadows = False
        renderer.remove_mesh("ball")
        renderer.set_mesh("ball", *ball([0.0, 3.0, 1.0], 0.4), mask_id=1)
        unshadowed = renderer.render(T)
        assert mean_brightness(unshadowed.color, *ground_pixel(T, [1.0, 3.0, 0.0])) > 0.9 * min(lit)


def test_lighting_and_background_change_the_colours_only(exact_renderer):
    T = trunk_view()
    before = exact_renderer.render(T)
    try:
        exact_renderer.set_background(Background(zenith_color=(0.9, 0.1, 0.1), horizon_color=(0.9, 0.2, 0.2)))
        exact_renderer.set_lighting(Lighting(light_direction=(0.0, 1.0, -0.2), ambient_color=(0.1, 0.1, 0.1)))
        after = exact_renderer.render(T)
    finally:
        exact_renderer.set_background(Background())
        exact_renderer.set_lighting(Lighting())
    np.testing.assert_array_equal(after.depth, before.depth)
    sky = before.depth == 0
    assert after.color[sky][:, 0].mean() > after.color[sky][:, 2].mean()     # red sky now
    assert not np.array_equal(after.color[~sky], before.color[~sky])


@pytest.mark.parametrize("kwargs", [dict(near=0.0), dict(near=2.0, far=1.0), dict(static_shadow_map_size=10),
                                    dict(cylinder_segments=2), dict(lod_tolerance=-1.0)])
def test_invalid_configuration_is_rejected(kwargs):
    with pytest.raises(ValueError):
        Renderer(CAMERA, **kwargs)


def test_invalid_meshes_and_poses_are_rejected(exact_renderer):
    vertices, faces, colors = ball([3.0, 0.0, 1.0], 0.3)
    bad = [(vertices[:, :2], faces, colors[:, :2], 1), (vertices, faces + len(vertices), colors, 1),
           (vertices, faces, colors * 2.0, 1), (vertices, faces, colors, 0), (vertices, faces, colors, 256),
           (np.where(np.arange(len(vertices))[:, None] == 0, np.nan, vertices), faces, colors, 1)]
    for case in bad:
        with pytest.raises(ValueError):
            exact_renderer.set_mesh("bad", *case)
    for pose in (np.eye(3), np.full((4, 4), np.nan), np.diag([2.0, 1.0, 1.0, 1.0])):
        with pytest.raises(ValueError):
            exact_renderer.render(pose)
    with pytest.raises(ValueError):
        Lighting(light_direction=(0.0, 0.0, 0.0)).validate()
    with pytest.raises(ValueError):
        Background(checker_size=0.0).validate()


def test_renderers_sharing_a_thread_keep_their_own_scenes(exact_renderer):
    T = trunk_view()
    alone = exact_renderer.render(T)
    with Renderer(CAMERA) as other:          # creating a context makes it current
        other.set_static_scene(World())
        empty = other.render(T)
        again = exact_renderer.render(T)
    np.testing.assert_array_equal(again.depth, alone.depth)
    expected, _ = analytic_cylinder_depth(T, TRUNK)
    assert np.all(empty.depth[interior(np.isfinite(expected))] != alone.depth[interior(np.isfinite(expected))])


def test_winding_of_a_dynamic_mesh_does_not_change_what_is_drawn(exact_renderer):
    T = trunk_view()
    vertices, faces, colors = ball([3.0, -1.0, 1.2], 0.4)
    frames = []
    try:
        for name, f in (("ccw", faces), ("cw", faces[:, ::-1]), ("open", faces[1:])):
            exact_renderer.set_mesh("ball", vertices, f, colors, mask_id=5)
            frames.append(exact_renderer.render(T))
    finally:
        exact_renderer.remove_mesh("ball")
    np.testing.assert_allclose(frames[0].depth, frames[1].depth, atol=1e-4)   # interpolation order only
    np.testing.assert_array_equal(frames[0].mask, frames[1].mask)
    assert (frames[0].mask == 5).sum() > 1000
    # The open one is drawn two-sided: its inside shows through the hole, its outline is the same.
    assert abs(int((frames[2].mask == 5).sum()) - int((frames[0].mask == 5).sum())) < 50
