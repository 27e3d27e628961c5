"""External multi-view import: NeRF transforms.json + 2-D keypoints -> triangulated ground truth -> scored grid."""

import json

import numpy as np
import pytest

from active_hpe.camera import PinholeCamera, transform_points
from active_hpe.datagen import import_cli
from active_hpe.datagen.dataset import load_dataset
from active_hpe.datagen.multiview_import import (OPENGL_TO_OPTICAL, ImportConfig, import_capture, read_keypoints,
                                                 read_transforms)
from active_hpe.datagen.render_task import torso_centre
from active_hpe.camera import look_at
from active_hpe.hemisphere import HemisphereGrid
from active_hpe.human import default_body_model
from active_hpe.keypoints import LEFT_HIP, RIGHT_HIP
from active_hpe.metrics import view_error
from active_hpe.render.projection import invert_transform

CAMERA = PinholeCamera()
HEADING = np.radians(40.0)
PLACE = np.array([1.0, -2.0, 0.0])
# (absolute azimuth column, elevation row) of the views in the capture; the last one is off the grid.
CELLS = [(a, e) for a in range(0, 24, 3) for e in (0, 1)]
OFF_GRID_ELEVATION_DEG = 65.0


def person():
    """The body's rest keypoints (human frame) and the same placed in the world, facing HEADING."""
    local = default_body_model().regress_keypoints(default_body_model().rest_vertices(0))
    c, s = np.cos(HEADING), np.sin(HEADING)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return local, local @ rotation.T + PLACE


def capture_poses(world):
    grid = HemisphereGrid()
    centre = torso_centre(world)
    directions = grid.directions(HEADING)
    rng = np.random.default_rng(0)
    poses = [look_at(centre + rng.uniform(3.0, 4.0) * directions[a, e], centre) for a, e in CELLS]
    up = np.radians(OFF_GRID_ELEVATION_DEG)
    poses.append(look_at(centre + 3.5 * np.array([np.cos(HEADING) * np.cos(up), np.sin(HEADING) * np.cos(up), np.sin(up)]),
                         centre))
    return poses


def project(world, T):
    return CAMERA.project(transform_points(invert_transform(T), world))


def rows(xy, confidence):
    return [[float(x), float(y), float(c)] for (x, y), c in zip(xy[:17], confidence[:17])]


def write_capture(folder, world, estimate_offset_px):
    """transforms.json (OpenGL camera-to-world, edge-convention principal point), labels and HPE output."""
    folder.mkdir(parents=True)
    poses = capture_poses(world)
    frames, labels, estimates = [], {}, {}
    for v, T in enumerate(poses):
        name = f"images/r_{v:03d}.png"
        frames.append({"file_path": name, "transform_matrix": (T @ OPENGL_TO_OPTICAL).tolist()})
        gt = project(world, T)
        labels[name] = rows(gt, np.ones(18))
        shifted = gt + [estimate_offset_px(v), 0.0]
        estimates[name] = rows(shifted, np.ones(18))
    estimates[frames[1]["file_path"]] = rows(np.full((18, 2), np.nan), np.zeros(18))   # HPE missed view 1
    transforms = {"fl_x": CAMERA.fx, "fl_y": CAMERA.fy, "cx": CAMERA.cx + 0.5, "cy": CAMERA.cy + 0.5,
                  "w": CAMERA.width, "h": CAMERA.height, "frames": frames}
    (folder / "transforms.json").write_text(json.dumps(transforms))
    (folder / "annotations.json").write_text(json.dumps(labels))
    (folder / "estimates.json").write_text(json.dumps(estimates))
    return poses


def offset(v):
    return 2.0 + 3.0 * v   # px, different in every view


def test_transforms_json_is_read_in_the_nerf_convention(tmp_path):
    _, world = person()
    poses = write_capture(tmp_path / "c", world, offset)
    views = read_transforms(tmp_path / "c" / "transforms.json")
    assert len(views) == len(poses) and views[0].camera == CAMERA
    for view, T in zip(views, poses):
        np.testing.assert_allclose(view.T_world_camera, T, atol=1e-12)
    angle = {"camera_angle_x": 2.0 * np.arctan(320.0 / 385.0), "w": 640, "h": 480,
             "frames": [{"file_path": "a", "transform_matrix": np.eye(4).tolist()}]}
    (tmp_path / "t.json").write_text(json.dumps(angle))
    camera = read_transforms(tmp_path / "t.json")[0].camera
    assert camera.fx == pytest.approx(385.0) and camera.cx == 320.0
    (tmp_path / "t.json").write_text(json.dumps({"frames": [{"file_path": "a", "transform_matrix": np.eye(4).tolist()}]}))
    with pytest.raises(ValueError, match="image size"):
        read_transforms(tmp_path / "t.json")


def test_import_triangulates_reprojects_places_views_on_the_grid_and_scores_them(tmp_path):
    local, world = person()
    poses = write_capture(tmp_path / "c", world, offset)
    views = read_transforms(tmp_path / "c" / "transforms.json")
    estimates = read_keypoints(tmp_path / "c" / "estimates.json", views)
    labels = read_keypoints(tmp_path / "c" / "annotations.json", views)
    record = import_capture(views, estimates, labels, ImportConfig(), pose_id=4)
    filled = np.isfinite(record.errors)
    assert filled.sum() == len(CELLS)                  # the 65 deg view is in no cell
    for v, cell in enumerate(CELLS):
        assert filled[cell], cell
        # Ground truth = the reprojection of the triangulated skeleton, i.e. the true projection.
        np.testing.assert_allclose(record.gt_keypoints[cell], project(world, poses[v]), atol=1e-4)
        expected = view_error(project(world, poses[v]), estimates[0][v], estimates[1][v])
        assert record.errors[cell] == pytest.approx(expected, abs=1e-6)
    assert record.errors[CELLS[1]] == 1.0              # the view where the HPE missed the person
    assert record.pose_source == "import" and record.pose_id == 4
    # The skeleton comes back in the human frame: facing +x, origin under the pelvis.
    hips = 0.5 * (local[LEFT_HIP] + local[RIGHT_HIP])
    np.testing.assert_allclose(record.keypoints_3d[:, :2], local[:, :2] - hips[:2], atol=1e-4)


def test_without_labels_the_hpe_output_is_triangulated_robustly(tmp_path):
    _, world = person()
    rng = np.random.default_rng(1)
    noise = rng.normal(0.0, 1.5, 64)
    poses = write_capture(tmp_path / "c", world, lambda v: noise[v] + (40.0 if v == 5 else 0.0))   # view 5 is far off
    views = read_transforms(tmp_path / "c" / "transforms.json")
    record = import_capture(views, read_keypoints(tmp_path / "c" / "estimates.json", views), None, ImportConfig(), 0)
    for v in (0, 2, 7):
        error = np.linalg.norm(record.gt_keypoints[CELLS[v]][:17] - project(world, poses[v])[:17], axis=1)
        assert np.median(error) < 3.0
    assert record.errors[CELLS[5]] > record.errors[CELLS[0]]


def test_the_command_line_tool_writes_a_dataset(tmp_path, capsys):
    _, world = person()
    write_capture(tmp_path / "pose_a", world, offset)
    write_capture(tmp_path / "pose_b", world, lambda v: 1.0)
    (tmp_path / "broken").mkdir()
    import_cli.main(["--output", str(tmp_path / "out"), str(tmp_path / "pose_a"), str(tmp_path / "broken"),
                     str(tmp_path / "pose_b")])
    assert "skipping" in capsys.readouterr().err
    dataset = load_dataset(tmp_path / "out")
    assert len(dataset) == 2 and dataset.metadata["source"] == "import"
    assert np.isfinite(dataset.errors).sum() == 2 * len(CELLS)
    assert np.nanmedian(dataset.errors[1]) < np.nanmedian(dataset.errors[0])   # 1 px off vs 2-50 px off


def test_without_estimates_the_hpe_runs_on_the_images_in_rgb(tmp_path):
    import cv2

    from active_hpe.datagen.multiview_import import estimate_keypoints

    class RedFinder:
        """Reports one keypoint at the image's red square: checks the image reaches the HPE as RGB."""

        def estimate(self, rgb):
            ys, xs = np.nonzero((rgb[:, :, 0] > 200) & (rgb[:, :, 2] < 50))
            xy, confidence = np.full((18, 2), np.nan), np.zeros(18)
            if len(xs):
                xy[0], confidence[0] = [xs.mean(), ys.mean()], 1.0
            return xy, confidence

    _, world = person()
    write_capture(tmp_path / "c", world, offset)
    views = read_transforms(tmp_path / "c" / "transforms.json")[:2]
    (tmp_path / "c" / "images").mkdir()
    for v, view in enumerate(views):
        image = np.zeros((480, 640, 3), np.uint8)
        image[100 + 10 * v:110 + 10 * v, 200:210] = (0, 0, 255)        # BGR red on disk
        cv2.imwrite(str(tmp_path / "c" / view.file_path), image)
    xy, confidence = estimate_keypoints(tmp_path / "c", views, RedFinder())
    np.testing.assert_allclose(xy[:, 0], [[204.5, 104.5], [204.5, 114.5]])
    assert np.all(confidence[:, 0] == 1.0) and not np.any(confidence[:, 1:])
    with pytest.raises(ValueError, match="cannot read"):
        estimate_keypoints(tmp_path / "c", read_transforms(tmp_path / "c" / "transforms.json")[2:3], RedFinder())
