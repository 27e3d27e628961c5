import numpy as np
import pytest

from active_hpe.keypoints import NUM_COCO, NUM_KEYPOINTS, with_neck
from active_hpe.metrics import ERROR_BINS, bbox_size, frame_metrics, quantise_error

GT = np.column_stack([np.linspace(0, 50, NUM_COCO), np.linspace(0, 100, NUM_COCO)])


def test_perfect_estimate():
    m = frame_metrics(GT, GT, np.ones(NUM_COCO))
    assert (m.pck, m.mse, m.detection_rate, m.view_error) == (1.0, 0.0, 1.0, 0.0)
    assert m.bbox_size == pytest.approx(100.0)


def test_errors_relative_to_box_size():
    est = GT.copy()
    est[0] += [30.0, 40.0]          # 50 px off: half the box, wrong for PCK
    est[1, 0] += 10.0               # 10 px off: within 0.1 s = 10 px, right
    m = frame_metrics(GT, est, np.ones(NUM_COCO))
    assert m.pck == pytest.approx(16 / 17)
    assert m.mse == pytest.approx((2500 + 100) / 17)
    assert m.view_error == pytest.approx((0.5 + 0.1) / 17)


def test_undetected_keypoints_count_as_wrong_and_one():
    est = GT.copy()
    conf = np.ones(NUM_COCO)
    conf[:4] = 0.0
    est[4] = np.nan                 # NaN with a confidence is missing too
    m = frame_metrics(GT, est, conf)
    assert m.detection_rate == pytest.approx(12 / 17)
    assert m.pck == pytest.approx(12 / 17)
    assert m.view_error == pytest.approx(5 / 17)
    assert m.mse == 0.0


def test_far_error_is_capped_at_one():
    est = GT + 1e4
    assert frame_metrics(GT, est, np.ones(NUM_COCO)).view_error == 1.0


def test_nothing_detected():
    m = frame_metrics(GT, np.full((NUM_COCO, 2), np.nan), np.zeros(NUM_COCO))
    assert m.pck == 0.0 and m.view_error == 1.0 and np.isnan(m.mse)


def test_bbox_ignores_missing_ground_truth_and_neck():
    gt = np.vstack([GT, [[1e3, 1e3]]])      # index 17 (neck) does not count
    gt[3] = np.nan
    assert bbox_size(gt) == pytest.approx(100.0)
    with pytest.raises(ValueError):
        bbox_size(np.full((NUM_COCO, 2), np.nan))


def test_quantisation_bins():
    assert quantise_error([0.0, 0.0476, 0.048, 0.5, 0.999, 1.0, 1.5]).tolist() == [0, 0, 1, 10, 20, 20, 20]
    assert ERROR_BINS == 21


def test_neck_is_mid_shoulder_and_needs_both():
    xy, conf = with_neck(GT, np.ones(NUM_COCO))
    assert xy.shape == (NUM_KEYPOINTS, 2)
    np.testing.assert_allclose(xy[17], 0.5 * (GT[5] + GT[6]))
    c = np.ones(NUM_COCO)
    c[6] = 0.0
    xy, conf = with_neck(GT, c)
    assert np.isnan(xy[17]).all() and conf[17] == 0.0
