"""The training augmentation: keypoint and confidence noise shaped like BlazePose's own jitter."""

import numpy as np
import pytest
import torch

from active_hpe.poseerrnet.features import CONFIDENCES, COORDINATES, NUM_FEATURES
from active_hpe.poseerrnet.training import TrainConfig, _augment


def features(confidence, n=20000):
    x = torch.zeros(n, NUM_FEATURES)
    x[:, CONFIDENCES] = torch.as_tensor(confidence, dtype=torch.float32)
    return x


def shifts(config, confidence):
    x = features(confidence)
    moved = _augment(x, config, torch.Generator().manual_seed(0))
    d = (moved[:, COORDINATES] - x[:, COORDINATES]).reshape(len(x), -1, 2)
    return torch.linalg.norm(d, dim=-1).numpy()


def test_the_default_noise_is_gaussian_and_skips_missing_keypoints():
    confidence = np.ones(18)
    confidence[3] = 0.0
    d = shifts(TrainConfig(keypoint_noise=0.02), confidence)
    assert np.all(d[:, 3] == 0.0)
    # The length of a 2-D Gaussian (Rayleigh): median 1.177 sigma, p90 2.146 sigma.
    assert np.median(d[:, 0]) == pytest.approx(0.02 * 1.1774, rel=0.03)
    assert np.percentile(d[:, 0], 90) / np.median(d[:, 0]) == pytest.approx(1.823, rel=0.03)


def test_low_confidence_keypoints_move_more_and_the_tail_is_heavy():
    confidence = np.linspace(0.05, 1.0, 18)
    config = TrainConfig(keypoint_noise=0.013, keypoint_noise_low_confidence=0.03, keypoint_noise_tail=0.9)
    d = shifts(config, confidence)
    medians = np.median(d, axis=0)
    assert np.all(np.diff(medians) < 0)   # the lower the confidence, the larger the shift
    # Medians as measured (active_hpe.poseerrnet.training.TrainConfig): ~0.014 when sure, ~0.04 when not.
    assert medians[-1] == pytest.approx(0.013 * 1.10, rel=0.05)
    assert medians[0] == pytest.approx((0.013 + 0.03 * 0.95) * 1.10, rel=0.05)
    ratio = np.percentile(d[:, -1], 90) / medians[-1]
    assert ratio == pytest.approx(3.83, rel=0.05)


def test_confidence_logit_noise_moves_every_confidence_level_alike_in_logit_space():
    confidence = np.linspace(0.05, 0.995, 18)
    confidence[3] = 0.0
    x = features(confidence)
    config = TrainConfig(keypoint_noise=0.0, confidence_noise=0.0, confidence_logit_noise=0.37)
    moved = _augment(x, config, torch.Generator().manual_seed(0))[:, CONFIDENCES].numpy()
    assert np.all(moved[:, 3] == 0.0)     # a missing keypoint stays missing
    detected = np.arange(18) != 3
    assert np.all((moved[:, detected] > 0.0) & (moved[:, detected] <= 1.0))
    logit = lambda c: np.log(c / (1 - c))
    change = np.abs(logit(moved[:, detected]) - logit(confidence[detected]))
    # |N(0, sigma)|: median 0.674 sigma, as measured on BlazePose (0.25) for every confidence level.
    assert np.median(change, axis=0) == pytest.approx(np.full(17, 0.674 * 0.37), rel=0.05)


def test_negative_noise_settings_are_refused():
    for name in ("keypoint_noise_low_confidence", "keypoint_noise_tail", "confidence_logit_noise"):
        with pytest.raises(ValueError, match=name):
            TrainConfig(**{name: -0.1}).validate()
