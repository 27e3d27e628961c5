"""The camera simulator's ROS-free parts: parameters, depth sensor model, encodings, frames."""

import contextlib
import os

import numpy as np
import pytest
import yaml

from active_hpe.camera import look_at, rigid_transform
from active_hpe.render.camera_sim import PERSON_MASK_ID, CameraSimConfig, CameraSimulator
from active_hpe.render.depth_sensor import DepthSensor, DepthSensorConfig, encode_depth

CONFIG_FILE = os.path.join(os.path.dirname(__file__), "..", "..", "config", "camera.yaml")


def test_the_shipped_config_is_valid_and_complete():
    with open(CONFIG_FILE) as stream:
        params = yaml.safe_load(stream)
    config = CameraSimConfig.from_params(params)
    assert set(params) == set(CameraSimConfig.__dataclass_fields__)   # every parameter documented there
    assert (config.width, config.height, config.rate) == (640, 480, 15.0)


# A D435's depth imager (87 x 58 deg at 424 x 240).
DEPTH_INTRINSICS = {"depth_width": 424, "depth_height": 240, "depth_fx": 223.4, "depth_fy": 223.4, "depth_cx": 211.5,
                    "depth_cy": 119.5}


@pytest.mark.parametrize("params, name", [
    ({"rate": 0.0}, "rate"), ({"width": 0}, "width"), ({"width": 640.5}, "width"), ({"fx": -1.0}, "fx"),
    ({"depth_encoding": "mono8"}, "depth_encoding"),
    ({"depth_min_range": 5.0, "depth_max_range": 1.0}, "depth_min_range"),
    ({"depth_noise_coefficient": -0.1}, "depth_noise_coefficient"), ({"frame_id": ""}, "frame_id"),
    ({"depth_noise": "yes"}, "depth_noise"), ({"shadows": 1}, "shadows"), ({"frame_rate": 15.0}, "frame_rate"),
    ({"depth_max_range": 200.0}, "depth_max_range"), ({"cy": float("nan")}, "cy"),
    ({**DEPTH_INTRINSICS, "depth_cx": float("inf")}, "depth_cx"), ({**DEPTH_INTRINSICS, "depth_height": -240}, "depth_height"),
])
def test_bad_parameters_are_named(params, name):
    with pytest.raises(ValueError) as error:
        CameraSimConfig.from_params(params)
    assert name in str(error.value)


def test_integers_are_accepted_for_floats():
    assert CameraSimConfig.from_params({"rate": 30, "fx": 400}).rate == 30.0


def test_depth_sensor_cuts_the_range_and_keeps_no_return():
    sensor = DepthSensor(DepthSensorConfig(min_range=0.5, max_range=5.0))
    depth = np.array([[0.0, 0.3, 0.5, 2.0], [4.99, 5.0, 5.01, 50.0]], np.float32)
    np.testing.assert_array_equal(sensor.measure(depth), np.float32([[0.0, 0.0, 0.5, 2.0], [4.99, 5.0, 0.0, 0.0]]))


def test_depth_noise_grows_with_depth_squared_and_repeats_by_seed():
    config = DepthSensorConfig(noise=True, noise_coefficient=0.004, max_range=20.0, seed=3)
    for z in (1.0, 4.0):
        depth = np.full((400, 400), z, np.float32)
        measured = DepthSensor(config).measure(depth)
        assert measured.mean() == pytest.approx(z, abs=0.01 * z * z)
        assert measured.std() == pytest.approx(0.004 * z * z, rel=0.05)
        np.testing.assert_array_equal(measured, DepthSensor(config).measure(depth))
    assert np.all(DepthSensor(config).measure(np.zeros((10, 10), np.float32)) == 0.0)   # no return stays


def test_depth_encodings():
    depth = np.array([[0.0, 1.2344, 70.0, 3.0]], np.float32)
    np.testing.assert_array_equal(encode_depth(depth, "16UC1"), [[0, 1234, 0, 3000]])
    assert encode_depth(depth, "16UC1").dtype == np.uint16
    assert encode_depth(depth, "32FC1").dtype == np.float32
    with pytest.raises(ValueError):
        encode_depth(depth, "mono16")


def test_quaternion_to_matrix():
    angle = 0.7
    T = rigid_transform((1, 2, 3), (0.0, 0.0, np.sin(angle / 2), np.cos(angle / 2)))
    c, s = np.cos(angle), np.sin(angle)
    np.testing.assert_allclose(T[:3, :3], [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], [1, 2, 3])
    for bad in ((0, 0, 0, 0), (0, 0, 0, 2.0), (np.nan, 0, 0, 1)):
        with pytest.raises(ValueError):
            rigid_transform((0, 0, 0), bad)


# The camera 1.5 m above the origin, looking along +x.
LOOKING_ALONG_X = look_at((0.0, 0.0, 1.5), (1.0, 0.0, 1.5))


@contextlib.contextmanager
def simulator_in_world(tmp_path, world_yaml, **params):
    """A CameraSimulator with the given private parameters in a world of that description, released after."""
    world = tmp_path / "world.yaml"
    world.write_text(world_yaml)
    simulator = CameraSimulator.from_config(CameraSimConfig.from_params({"world_description": str(world), **params}))
    try:
        yield simulator
    finally:
        simulator.release()


def test_simulator_frames_in_16uc1_with_the_world_and_a_person(tmp_path):
    with simulator_in_world(tmp_path, "trunks: [[4.0, 0.0, 0.3, 3.0]]\n", depth_encoding="16UC1") as simulator:
        frame = simulator.capture(LOOKING_ALONG_X)
        assert frame.depth.dtype == np.uint16 and frame.color.shape == (480, 640, 3)
        assert frame.depth[240, 320] == pytest.approx(3700, abs=3)         # 4 m minus the radius, in mm
        # A person stand-in (a small box) in front of the trunk shows in the mask.
        box = np.array([[x, y, z] for x in (1.9, 2.1) for y in (-0.1, 0.1) for z in (1.4, 1.6)], np.float32)
        faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                          [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]], np.int32)
        simulator.set_person(box, faces, np.full(box.shape, 0.5, np.float32))
        frame = simulator.capture(LOOKING_ALONG_X)
        assert frame.mask[240, 320] == PERSON_MASK_ID
        assert frame.depth[240, 320] == pytest.approx(1900, abs=3)
        simulator.remove_person()
        assert not np.any(simulator.capture(LOOKING_ALONG_X).mask)


def test_a_depth_stream_of_its_own_sees_wider_than_the_colour_image(tmp_path):
    # The depth imager of DEPTH_INTRINSICS and a trunk 40 deg to the left, outside the colour
    # camera's 34.5 deg half field of view.
    bearing = np.radians(40.0)
    with simulator_in_world(tmp_path, f"trunks: [[{4 * np.cos(bearing)}, {4 * np.sin(bearing)}, 0.3, 3.0]]\n",
                            **DEPTH_INTRINSICS) as simulator:
        frame = simulator.capture(LOOKING_ALONG_X)
        assert frame.depth.shape == (240, 424) and frame.color.shape == (480, 640, 3)
        assert frame.depth_metres.shape == (480, 640)
        column = int(round(211.5 - 223.4 * np.tan(bearing)))   # the trunk's axis, left of the centre
        # Optical depth of the trunk's near side: 4 cos(40 deg) minus about its radius.
        assert 2.7 < frame.depth[120, column] < 3.1
        assert not np.any(frame.depth_metres[:240])            # the colour view above the horizon: sky only
        assert (simulator.depth_camera.width, simulator.depth_camera.fx) == (424, 223.4)


def test_a_depth_stream_of_its_own_needs_all_its_intrinsics():
    with pytest.raises(ValueError) as error:
        CameraSimConfig.from_params({"depth_width": 424, "depth_height": 240, "depth_fx": 223.4})
    assert "depth_fy" in str(error.value)


def test_a_missing_world_file_names_the_parameter():
    with pytest.raises(ValueError) as error:
        CameraSimulator.from_config(CameraSimConfig(world_description="/nonexistent/world.yaml"))
    assert "world_description" in str(error.value)


def test_a_depth_camera_of_its_own_frame_sees_where_it_looks(tmp_path):
    # The colour camera looks along +x at a trunk 4 m away; the depth camera, in a frame of its own,
    # looks along -y at a trunk 3 m away: each stream shows its own trunk.
    looking_along_minus_y = look_at((0.0, 0.0, 1.5), (0.0, -1.0, 1.5))
    with simulator_in_world(tmp_path, "trunks: [[4.0, 0.0, 0.3, 3.0], [0.0, -3.0, 0.3, 3.0]]\n",
                            depth_frame_id="depth_camera") as simulator:
        frame = simulator.capture(LOOKING_ALONG_X, looking_along_minus_y)
        assert frame.depth[240, 320] == pytest.approx(2.7, abs=0.01)           # 3 m minus the radius
        assert frame.depth_metres[240, 320] == pytest.approx(3.7, abs=0.01)    # the colour view's own depth
        with pytest.raises(ValueError, match="T_world_depth"):
            simulator.capture(LOOKING_ALONG_X)


def test_the_depth_frame_must_differ_from_the_colour_frame():
    with pytest.raises(ValueError, match="depth_frame_id"):
        CameraSimConfig.from_params({"frame_id": "camera", "depth_frame_id": "camera"})
