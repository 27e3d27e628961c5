"""The generic ONNX keypoint backend, on tiny hand-built models whose output is known.

The toy heatmap model max-pools the image 4x and picks one colour channel per keypoint (1x1
convolution): keypoint 0's heatmap peaks where the image is red, 1 where green, 2 where blue. Its
mapping table sends those to the left hip, right hip and neck. The SimCC variant reduces the
full-resolution channel maps to per-axis vectors (one bin per input pixel). So a test image with a
red, a green and a blue blob has a known answer.
"""

import numpy as np
import onnx
import pytest
from onnx import TensorProto, helper

from active_hpe.hpe.backends import make_backend
from active_hpe.hpe.onnx_backend import crop_transform, decode_heatmaps, decode_simcc, keypoint_box
from active_hpe.keypoints import INDEX, NECK

INPUT_W, INPUT_H = 192, 256      # RTMPose's body input
POOL = 4
TOY_MAP = "name: toy_rgb\nnum_source_keypoints: 3\nkeypoints:\n  0: left_hip\n  1: right_hip\n  2: neck\n"


def toy_model(path, output_format):
    select = helper.make_tensor("select", TensorProto.FLOAT, [3, 3, 1, 1], np.eye(3, dtype=np.float32).ravel())
    if output_format == "heatmap":
        h, w = INPUT_H // POOL, INPUT_W // POOL
        nodes = [helper.make_node("MaxPool", ["image"], ["pooled"], kernel_shape=[POOL, POOL], strides=[POOL, POOL]),
                 helper.make_node("Conv", ["pooled", "select"], ["heatmaps"])]
        outputs = [helper.make_tensor_value_info("heatmaps", TensorProto.FLOAT, [1, 3, h, w])]
    else:
        nodes = [helper.make_node("Conv", ["image", "select"], ["channels"]),
                 helper.make_node("ReduceMax", ["channels"], ["simcc_x"], axes=[2], keepdims=0),
                 helper.make_node("ReduceMax", ["channels"], ["simcc_y"], axes=[3], keepdims=0)]
        outputs = [helper.make_tensor_value_info("simcc_x", TensorProto.FLOAT, [1, 3, INPUT_W]),
                   helper.make_tensor_value_info("simcc_y", TensorProto.FLOAT, [1, 3, INPUT_H])]
    graph = helper.make_graph(nodes, "toy_keypoints",
                              [helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, INPUT_H, INPUT_W])],
                              outputs, initializer=[select])
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, str(path))


@pytest.fixture(params=["heatmap", "simcc"])
def backend(request, tmp_path):
    model_path = tmp_path / f"toy_{request.param}.onnx"
    toy_model(model_path, request.param)
    map_path = tmp_path / "toy_rgb.yaml"
    map_path.write_text(TOY_MAP)
    # mean 0, std 255: the network sees the image in [0, 1], so peaks are 1 and the background 0.
    backend = make_backend("onnx", model_path=str(model_path), keypoint_map=str(map_path),
                           output_format=request.param, simcc_split_ratio=1.0,
                           input_mean=[0.0, 0.0, 0.0], input_std=[255.0, 255.0, 255.0], min_confidence=0.5)
    # Half an output cell (POOL input pixels for heatmaps, one for SimCC) in image pixels on the first
    # frame (an input pixel is 640 / 192 image pixels), plus the blob's sampling.
    backend.first_frame_tolerance = 0.5 * (POOL if request.param == "heatmap" else 1) * 640 / INPUT_W + 1.5
    yield backend
    backend.close()


def image_with_blobs(centres, size=(480, 640), sigma=6.0):
    rows, cols = np.mgrid[:size[0], :size[1]]
    image = np.zeros(size + (3,))
    for channel, (x, y) in enumerate(centres):
        image[..., channel] = 255.0 * np.exp(-((cols - x) ** 2 + (rows - y) ** 2) / (2 * sigma ** 2))
    return np.round(image).astype(np.uint8)


CENTRES = [(200, 300), (420, 310), (310, 120)]     # left hip, right hip, neck
MAPPED = [INDEX["left_hip"], INDEX["right_hip"], NECK]


def test_finds_each_coloured_blob_where_it_is(backend):
    xy, confidence = backend.estimate(image_with_blobs(CENTRES))
    np.testing.assert_allclose(xy[MAPPED], CENTRES, atol=backend.first_frame_tolerance)
    assert np.all(confidence[MAPPED] > 0.9)
    others = [i for i in range(18) if i not in MAPPED]
    assert not np.any(confidence[others]) and np.all(np.isnan(xy[others]))
    assert backend.name.startswith("onnx:toy_")


def test_the_second_frame_crops_around_the_first_skeleton_and_is_finer(backend):
    image = image_with_blobs(CENTRES)
    first, _ = backend.estimate(image)
    second, _ = backend.estimate(image)
    # The crop (keypoint box x 1.4 = 308 x 266 px) gives 0.62 input px per image px instead of 0.3:
    # about half the quantisation error (without the crop both frames are the same).
    error_first, error_second = (np.abs(xy[MAPPED] - CENTRES).max() for xy in (first, second))
    assert error_second < 0.7 * error_first
    assert error_second <= 0.55 * backend.first_frame_tolerance


def test_a_dark_image_has_no_keypoints_and_the_tracker_resets(backend):
    backend.estimate(image_with_blobs(CENTRES))
    xy, confidence = backend.estimate(np.zeros((480, 640, 3), np.uint8))
    assert not np.any(confidence) and np.all(np.isnan(xy))
    # Blobs far from the old crop are found again: the crop went back to the whole image.
    far = [(40, 440), (600, 40), (60, 60)]
    xy, _ = backend.estimate(image_with_blobs(far))
    np.testing.assert_allclose(xy[MAPPED], far, atol=backend.first_frame_tolerance)


def test_bad_images_are_rejected(backend):
    with pytest.raises(ValueError):
        backend.estimate(np.zeros((480, 640), np.uint8))


def test_crop_transform_maps_the_box_centre_to_the_input_centre_without_distortion():
    M = crop_transform((100.0, 50.0, 40.0, 80.0), (192, 256))
    assert M[0, 0] == M[1, 1] == pytest.approx(min(192 / 40, 256 / 80))
    np.testing.assert_allclose(M @ [100.0, 50.0, 1.0], [95.5, 127.5])


def test_whole_image_box_maps_pixel_edges_to_the_input_edges():
    M = crop_transform((319.5, 239.5, 640.0, 480.0), (192, 256))
    # Width limits (0.3): the image's left edge (-0.5) lands on the input's left edge (-0.5).
    np.testing.assert_allclose(M @ [-0.5, 239.5, 1.0], [-0.5, 127.5])
    np.testing.assert_allclose(M @ [639.5, 239.5, 1.0], [191.5, 127.5])


def test_heatmap_decoding_of_a_known_peak_with_quarter_pixel_refinement():
    heatmaps = np.zeros((1, 8, 6), np.float32)
    heatmaps[0, 5, 2] = 1.0
    heatmaps[0, 5, 3] = 0.5          # right neighbour higher than the left: +0.25 in x
    xy, value = decode_heatmaps(heatmaps, (24, 32))
    np.testing.assert_allclose(xy[0], [(2.25 + 0.5) * 4 - 0.5, (5 + 0.5) * 4 - 0.5])
    assert value[0] == 1.0


def test_simcc_decoding_uses_the_split_ratio_and_the_weaker_peak():
    x, y = np.zeros((1, 20)), np.zeros((1, 30))
    x[0, 7], y[0, 12] = 0.9, 0.6
    xy, value = decode_simcc(x, y, 2.0)
    np.testing.assert_allclose(xy[0], [3.5, 6.0])
    assert value[0] == pytest.approx(0.6)


def test_keypoint_box_needs_two_points():
    xy = np.full((18, 2), np.nan)
    confidence = np.zeros(18)
    assert keypoint_box(xy, confidence, 1.5) is None
    xy[0], xy[1], confidence[:2] = (10, 20), (30, 60), 1.0
    assert keypoint_box(xy, confidence, 1.5) == pytest.approx((20.0, 40.0, 30.0, 60.0))


def test_bad_configurations_name_the_field(tmp_path):
    with pytest.raises(ValueError, match="model_path"):
        make_backend("onnx", model_path=str(tmp_path / "missing.onnx"))
    model_path = tmp_path / "toy.onnx"
    toy_model(model_path, "heatmap")
    with pytest.raises(ValueError, match="output_format"):
        make_backend("onnx", model_path=str(model_path), output_format="paf")
    with pytest.raises(ValueError, match="SimCC"):
        make_backend("onnx", model_path=str(model_path), output_format="simcc")
    with pytest.raises(ValueError, match="unknown HPE backend"):
        make_backend("openpose")
    with pytest.raises(TypeError):
        make_backend("onnx", model_path=str(model_path), no_such_option=1)


def test_a_map_for_another_layout_is_refused_at_the_first_frame(tmp_path):
    model_path = tmp_path / "toy.onnx"
    toy_model(model_path, "heatmap")
    backend = make_backend("onnx", model_path=str(model_path), keypoint_map="coco17", output_format="heatmap")
    with pytest.raises(ValueError, match="expects 17"):
        backend.estimate(np.zeros((480, 640, 3), np.uint8))
