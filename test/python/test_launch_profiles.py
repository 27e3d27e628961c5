"""The map profiles of launch/world.launch, read by roslaunch's own loader (no master): from depth alone
by default with config/online_map.yaml winning over the nodes' files, the world's OctoMap on request."""

import os
import sys

import pytest
import roslaunch.config as roslaunch_config
import yaml


ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
WORLD_LAUNCH = os.path.join(ROOT, "launch", "world.launch")


def launch_params(*args):
    # roslaunch's loader reads the launch arguments (name:=value) from sys.argv.
    saved = sys.argv
    sys.argv = ["roslaunch", *args]
    try:
        config = roslaunch_config.load_config_default([WORLD_LAUNCH], None, verbose=False)
    finally:
        sys.argv = saved
    return {name: param.value for name, param in config.params.items()}


def flatten(tree, prefix=""):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from flatten(value, f"{prefix}/{key}")
        else:
            yield f"{prefix}/{key}", value


def test_the_default_flies_on_the_map_from_depth_with_the_online_profile():
    params = launch_params()
    with open(os.path.join(ROOT, "config", "online_map.yaml"), encoding="utf-8") as stream:
        profile = dict(flatten(yaml.safe_load(stream)))
    assert profile, "config/online_map.yaml is empty"
    for name, value in profile.items():
        assert params.get(name) == value, name
    assert "/mapping/prior_map" not in params or params["/mapping/prior_map"] == ""


def test_prior_map_starts_from_the_worlds_octomap_with_the_nodes_own_settings():
    params = launch_params("prior_map:=true")
    assert params["/mapping/prior_map"].endswith(os.path.join("worlds", "open", "world.bt"))
    assert params["/planner/observed_space/enabled"] is False
    assert params["/planner/optimizer/min_clearance"] == pytest.approx(0.4)
    assert params["/camera_sim_node/depth_width"] != 424


def test_lockstep_by_default_with_every_acknowledger_acknowledging():
    params = launch_params()
    with open(os.path.join(ROOT, "config", "lockstep.yaml"), encoding="utf-8") as stream:
        profile = dict(flatten(yaml.safe_load(stream)))
    for name, value in profile.items():
        assert params.get(name) == value, name
    # Each node the simulator waits for is told to acknowledge: a missing one would stall every frame.
    for node in params["/quadrotor_sim/clock/acknowledgers"]:
        if node != "/human/state":   # the simulator's own subscription acknowledges it
            assert params.get(f"{node}/frame_ack") is True, node
    assert params["/planner/map_node"] in params["/quadrotor_sim/clock/acknowledgers"]
    assert params["/traj_server/command_on_odometry"] is True


def test_without_lockstep_every_node_runs_on_its_own_timers():
    params = launch_params("lockstep:=false")
    assert params["/quadrotor_sim/clock/lockstep"] is False
    assert params.get("/planner/frame_ack", False) is False
    assert params.get("/traj_server/command_on_odometry", False) is False
    assert params.get("/hpe_node/frame_ack", False) is False
