"""Routes keep clear of trunks; the motion is deterministic, continuous and follows its script."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from active_hpe.human.motion import HumanMotion, Scenario, load_scenario
from active_hpe.human.route import RouteConfig, RoutePlanner, trunk_clearance
from active_hpe.world import World


def forest(seed=4, count=40):
    rng = np.random.default_rng(seed)
    trunks = np.column_stack([rng.uniform(-10, 10, count), rng.uniform(-10, 10, count),
                              rng.uniform(0.15, 0.4, count), np.full(count, 8.0)])
    far = np.linalg.norm(trunks[:, :2], axis=1) > 2.0   # the origin stays free for the start
    return World.from_trunks(trunks[far])


def dense_samples(route, spacing=0.01):
    points = [route[0]]
    for a, b in zip(route[:-1], route[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        points.extend(a + np.linspace(0, 1, n)[1:, None] * (b - a))
    return np.array(points)


def test_clearance_of_a_hand_made_trunk():
    trunks = np.array([[1.0, 0.0, 0.5, 5.0]])
    np.testing.assert_allclose(trunk_clearance([[3.0, 0.0], [1.0, 0.5]], trunks), [1.5, 0.0])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_routes_never_come_within_the_clearance_of_a_trunk(seed):
    world = forest(seed)
    planner = RoutePlanner(world, RouteConfig(clearance=0.8))
    rng = np.random.default_rng(seed)
    start = np.zeros(2)
    for _ in range(5):
        goal = planner.random_reachable_point(rng, start)
        route = planner.plan(start, goal)
        np.testing.assert_allclose(route[0], start)
        np.testing.assert_allclose(route[-1], goal)
        assert trunk_clearance(dense_samples(route), world.trunks).min() >= 0.8 - 1e-9
        start = goal


def test_a_trunk_between_start_and_goal_is_walked_around():
    world = World.from_trunks([[0.0, 0.0, 0.5, 5.0]])
    route = RoutePlanner(world, RouteConfig(clearance=0.5)).plan([-3.0, 0.0], [3.0, 0.0])
    assert len(route) > 2
    assert trunk_clearance(dense_samples(route), world.trunks).min() >= 0.5 - 1e-9
    # Not much longer than the shortest way around the inflated trunk (~6.9 m).
    assert np.sum(np.linalg.norm(np.diff(route, axis=0), axis=1)) < 7.6


def test_blocked_goal_is_rejected():
    planner = RoutePlanner(World.from_trunks([[2.0, 0.0, 0.5, 5.0]]), RouteConfig(clearance=0.5))
    with pytest.raises(ValueError):
        planner.plan([0.0, 0.0], [2.2, 0.0])


def walking_scenario(seed):
    return Scenario(seed=seed, world=forest(), speed=1.2, clearance=0.8,
                    script=[{"walk": {"random_goals": 2}}, {"gesture": "wave", "duration": 2.0},
                            {"walk": {"waypoints": [[0.0, 0.0]]}}])


def test_same_seed_same_motion_and_other_seed_other_motion():
    a, b, c = HumanMotion(walking_scenario(5)), HumanMotion(walking_scenario(5)), HumanMotion(walking_scenario(6))
    times = np.linspace(0.0, 30.0, 61)
    pa = np.array([a.sample(t).position for t in times])
    np.testing.assert_array_equal(pa, [b.sample(t).position for t in times])
    assert not np.allclose(pa, [c.sample(t).position for t in times])


def test_walk_is_continuous_at_the_set_speed_and_gestures_stand_still():
    motion = HumanMotion(walking_scenario(5))
    dt = 0.05
    times = np.arange(0.0, motion.duration, dt)
    samples = [motion.sample(t) for t in times]
    positions = np.array([s.position for s in samples])
    steps = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    assert steps.max() <= 1.2 * dt + 1e-9                        # never faster than the speed, never jumps
    assert trunk_clearance(positions[:, :2], motion.scenario.world.trunks).min() >= 0.8 - 1e-9
    walking = [s for s in samples if s.activity == "walk"]
    assert np.median([np.linalg.norm(s.velocity) for s in walking]) == pytest.approx(1.2, rel=1e-6)
    waving = [s for s in samples if s.activity == "wave"]
    assert len(waving) == pytest.approx(2.0 / dt, abs=1)
    assert all(np.allclose(s.position, waving[0].position) and not np.any(s.velocity) for s in waving)
    # Heading follows the direction of travel.
    for s in walking[::10]:
        if np.linalg.norm(s.velocity) > 1.0 and abs(s.yaw_rate) < 0.1:
            assert np.cos(s.heading - np.arctan2(s.velocity[1], s.velocity[0])) > 0.99
    # The script loops: after its duration the person starts again from the start.
    np.testing.assert_allclose(motion.sample(motion.duration + 0.5).position, motion.sample(0.5).position)


def write_world(path, trunks, person_path):
    path.write_text(yaml.safe_dump({"format_version": 1, "ground": {"size_x": 30.0, "size_y": 30.0, "z": 0.0},
                                    "trunks": trunks, "person_start": [0.0, 0.0, 0.0], "person_path": person_path,
                                    "some_future_key": 1}))
    return path


def test_scenarios_in_config_load_with_a_world_description(tmp_path):
    world = write_world(tmp_path / "world.yaml", [[3.0, 4.0, 0.3, 8.0], [-5.0, 2.0, 0.3, 8.0]],
                        [[0.0, 0.0], [15.0, 0.0]])
    folder = Path(__file__).resolve().parents[2] / "config" / "scenarios"
    files = sorted(folder.glob("*.yaml"))
    assert len(files) >= 3
    for path in files:
        motion = HumanMotion(load_scenario(path, world))
        assert len(motion.scenario.world.trunks) == 2
        assert motion.sample(1.0).pose_spec is not None


def test_corridor_walk_goes_to_the_walkable_end_and_back(tmp_path):
    world = write_world(tmp_path / "world.yaml", [[5.0, 2.0, 0.3, 8.0]], [[0.0, 0.0], [15.0, 0.0]])
    scenario = load_scenario(Path(__file__).resolve().parents[2] / "config" / "scenarios" / "forest_corridor.yaml",
                             world)
    motion = HumanMotion(scenario)
    far_end = max(motion.sample(t).position[0] for t in np.arange(0.0, motion.duration, 0.1))
    assert far_end == pytest.approx(15.0 - RouteConfig().area_margin)
    assert np.all(np.abs([motion.sample(t).position[1] for t in np.arange(0.0, motion.duration, 0.1)]) < 1e-9)
    np.testing.assert_allclose(motion.sample(motion.duration - 0.5).position, [0.0, 0.0, 0.0])


def test_corridor_walk_needs_a_corridor():
    with pytest.raises(ValueError, match="person_path"):
        Scenario(world=forest(), script=[{"walk": {"person_path": "forward"}}]).validate()


def test_bad_scenarios_are_rejected():
    with pytest.raises(ValueError, match="unknown gesture"):
        Scenario(world=forest(), script=[{"gesture": "juggle", "duration": 1.0}]).validate()
    with pytest.raises(ValueError, match="speed"):
        Scenario(world=forest(), speed=0.0, script=[{"pose": "stand"}]).validate()
    with pytest.raises(ValueError, match="a walk has one of"):
        Scenario(world=forest(), script=[{"walk": 3}]).validate()


def test_scenario_files_with_unknown_keys_are_rejected(tmp_path):
    path = tmp_path / "typo.yaml"
    path.write_text("sped: 2.0\nscript:\n  - {pose: stand}\n")
    with pytest.raises(ValueError, match="sped"):
        load_scenario(path)


def test_free_grid_equals_brute_force_clearance():
    world = forest(7)
    config = RouteConfig(clearance=0.6, resolution=0.2)
    planner = RoutePlanner(world, config)
    ix, iy = np.meshgrid(np.arange(planner.shape[0]), np.arange(planner.shape[1]), indexing="ij")
    centres = np.column_stack([ix.ravel(), iy.ravel()]) * config.resolution + planner.lower
    brute = trunk_clearance(centres, world.trunks).reshape(planner.shape) >= config.clearance + config.resolution
    np.testing.assert_array_equal(planner.free, brute)
    assert 0.5 < planner.free.mean() < 1.0
