"""Pose parameters drawn by seed: determinism, source mixture, joint limits, ranges."""

import numpy as np
import pytest

from active_hpe.datagen.pose_sampler import (ELBOW_FLEXION, HIP_FLEXION, KNEE_FLEXION, UPPER_ARM_ELEVATION,
                                             PoseSampler, PoseSamplerConfig)


def angle_deg(a, b):
    a, b = np.asarray(a) / np.linalg.norm(a), np.asarray(b) / np.linalg.norm(b)
    return np.degrees(np.arccos(np.clip(a @ b, -1.0, 1.0)))


def same(a, b):
    return (a.source == b.source and a.body_shape == b.body_shape and a.appearance_seed == b.appearance_seed
            and a.heading == b.heading and a.camera_distance == b.camera_distance and a.lighting == b.lighting
            and a.spec.directions.keys() == b.spec.directions.keys()
            and all(np.array_equal(a.spec.directions[k], b.spec.directions[k]) for k in a.spec.directions))


def test_a_pose_depends_only_on_the_seed_and_its_index():
    sampler = PoseSampler(PoseSamplerConfig(), seed=5, num_body_shapes=4)
    assert same(sampler.sample(17), PoseSampler(PoseSamplerConfig(), seed=5, num_body_shapes=4).sample(17))
    assert not same(sampler.sample(17), sampler.sample(18))
    assert not same(sampler.sample(17), PoseSampler(PoseSamplerConfig(), seed=6, num_body_shapes=4).sample(17))


def test_sources_follow_their_weights():
    sampler = PoseSampler(PoseSamplerConfig(source_weights={"walk": 3.0, "crouch": 1.0, "random": 0.0}), 0, 4)
    sources = [sampler.sample(i).source for i in range(2000)]
    assert set(sources) == {"walk", "crouch"}
    assert sources.count("walk") / 2000 == pytest.approx(0.75, abs=0.04)
    only = PoseSampler(PoseSamplerConfig(source_weights={"raise_arm_over_face": 1.0}), 0, 4)
    assert {only.sample(i).source for i in range(50)} == {"raise_arm_over_face"}


def test_random_poses_stay_within_the_joint_limits():
    sampler = PoseSampler(PoseSamplerConfig(source_weights={"random": 1.0}, standing_leg_probability=0.0), 1, 4)
    for i in range(300):
        d = sampler.sample(i).spec.directions
        for side in "LR":
            upper, fore = d[f"upperarm01.{side}"], d[f"lowerarm01.{side}"]
            elevation = np.degrees(np.arcsin(upper[2] / np.linalg.norm(upper)))
            assert UPPER_ARM_ELEVATION[0] - 1e-6 <= elevation <= UPPER_ARM_ELEVATION[1] + 1e-6
            assert angle_deg(upper, fore) <= ELBOW_FLEXION[1] + 1e-6
            thigh, shin = d[f"upperleg01.{side}"], d[f"lowerleg01.{side}"]
            flexion = np.degrees(np.arctan2(thigh[0], -thigh[2]))
            assert HIP_FLEXION[0] - 1e-6 <= flexion <= HIP_FLEXION[1] + 1e-6
            assert angle_deg(thigh, shin) <= KNEE_FLEXION[1] + 1e-6
            # The knee only bends backwards: the shin never swings in front of the thigh.
            assert np.arctan2(shin[0], -shin[2]) <= np.arctan2(thigh[0], -thigh[2]) + 1e-9


def test_appearance_and_camera_distance_cover_their_ranges():
    config = PoseSamplerConfig(distance_min=3.0, distance_max=3.5)
    samples = [PoseSampler(config, 2, num_body_shapes=3).sample(i) for i in range(200)]
    distances = np.array([s.camera_distance for s in samples])
    assert distances.min() >= 3.0 and distances.max() <= 3.5 and distances.std() > 0.1
    assert {s.body_shape for s in samples} == {0, 1, 2}
    assert len({s.appearance_seed for s in samples}) == 200
    assert len({s.lighting.light_direction for s in samples}) == 200
    for s in samples:
        s.lighting.validate()
        s.background.validate()
        assert s.lighting.light_direction[2] < 0      # the sun shines downwards


def test_bad_settings_name_the_field():
    with pytest.raises(ValueError, match="source_weights"):
        PoseSamplerConfig(source_weights={"walk": -1.0}).validate()
    with pytest.raises(ValueError, match="library_jitter_deg"):
        PoseSamplerConfig(library_jitter_deg=90.0).validate()
    with pytest.raises(ValueError, match="sun_elevation_deg"):
        PoseSamplerConfig(sun_elevation_deg=(50.0, 10.0)).validate()
    with pytest.raises(ValueError, match="body shape"):
        PoseSampler(PoseSamplerConfig(), 0, num_body_shapes=0)
