"""Offline mode: frames from folders and videos, the given camera pose, and scripts/field_from_video."""

import csv
import os
import subprocess
import sys

import cv2
import numpy as np
import pytest

from active_hpe.perception.offline import camera_pose, default_camera, read_frames, side_by_side

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
DATA = os.path.join(ROOT, "test", "data", "hpe")


def test_camera_pose_is_at_height_and_pitched_down():
    T = camera_pose(2.0, np.radians(30.0))
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 2.0])
    np.testing.assert_allclose(T[:3, 2], [np.cos(np.radians(30)), 0.0, -np.sin(np.radians(30))], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0)
    assert T[2, 1] < 0   # image y (down) points down in world


def test_default_camera_has_the_project_field_of_view():
    camera = default_camera(640, 480)
    assert 2 * np.degrees(np.arctan(320 / camera.fx)) == pytest.approx(69.0)


def test_frames_of_a_folder_in_name_order():
    frames = list(read_frames(DATA, fps=10.0))
    assert len(frames) == 12
    assert [t for _, t, _ in frames[:3]] == pytest.approx([0.0, 0.1, 0.2])
    first = cv2.cvtColor(cv2.imread(os.path.join(DATA, sorted(f for f in os.listdir(DATA) if f.endswith(".jpg"))[0])),
                         cv2.COLOR_BGR2RGB)
    np.testing.assert_array_equal(frames[0][2], first)


def test_frames_of_a_video(tmp_path):
    path = str(tmp_path / "clip.avi")
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"MJPG"), 20.0, (64, 48))
    for k in range(5):
        writer.write(np.full((48, 64, 3), 40 * k, np.uint8))
    writer.release()
    frames = list(read_frames(path))
    assert len(frames) == 5 and frames[4][1] == pytest.approx(0.2)
    assert abs(int(frames[3][2].mean()) - 120) <= 3


def test_unreadable_inputs_are_errors(tmp_path):
    with pytest.raises(ValueError, match="no images"):
        list(read_frames(str(tmp_path)))
    with pytest.raises(ValueError, match="cannot open"):
        list(read_frames(str(tmp_path / "missing.mp4")))


def test_side_by_side_scales_the_right_picture_to_the_left_height():
    out = side_by_side(np.zeros((480, 640, 3), np.uint8), np.zeros((240, 240, 3), np.uint8))
    assert out.shape == (480, 1120, 3)


def test_field_from_video_writes_a_picture_and_a_row_per_frame(tmp_path):
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "field_from_video"), DATA, str(tmp_path),
                    "--model", os.path.join(DATA, "known_poseerrnet.onnx"), "--every", "4",
                    "--intrinsics", "615", "615", "319.5", "239.5", "--camera-height", "1.6"],
                   check=True, capture_output=True)
    rows = list(csv.DictReader(open(tmp_path / "fields.csv")))
    assert [int(r["frame"]) for r in rows] == [0, 4, 8]
    assert all(r["status"] == "ok" and len(r["errors (e * A + a)"].split()) == 72 for r in rows)
    for r in rows:
        picture = cv2.imread(str(tmp_path / f"frame_{int(r['frame']):05d}.jpg"))
        assert picture.shape == (480, 1120, 3)
