"""One frame of the simulated person: what human_sim_node publishes, computed without ROS."""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from .body import default_body_model
from .goal_walk import GoalDirectedMotion, GoalWalkConfig
from .motion import HumanMotion
from .poses import aim_pose


@dataclass(frozen=True)
class HumanFrame:
    position: np.ndarray          # (3,) root in world
    orientation: np.ndarray       # (4,) x, y, z, w of the root (heading about z)
    heading: float
    velocity: np.ndarray          # (3,)
    yaw_rate: float
    keypoints_world: np.ndarray   # (18, 3)
    activity: str
    body_shape: int
    appearance_seed: int
    bone_names: tuple
    bone_rotations: np.ndarray    # (len(bone_names), 4) x, y, z, w local rotations


class HumanSimulator:
    """Samples the scenario's motion (or the walk to a goal given since), poses the body and places it
    in the world."""

    def __init__(self, scenario, body=None, goal_config=GoalWalkConfig()):
        self.body = body or default_body_model()
        self.shape = self.body.check_shape(scenario.body_shape)
        self.motion = GoalDirectedMotion(HumanMotion(scenario), goal_config)
        self.appearance_seed = int(scenario.appearance_seed)

    def set_goal(self, t, goal, heading=None):
        """See GoalDirectedMotion.set_goal: the route (K, 2), or ValueError (nothing changes)."""
        return self.motion.set_goal(t, goal, heading)

    def frame(self, t):
        sample = self.motion.sample(t)
        pose = aim_pose(self.body, self.shape, sample.pose_spec)
        posed = self.body.pose(self.shape, pose)
        turn = Rotation.from_euler("z", sample.heading)
        names = tuple(pose)
        rotations = np.array([pose[n].as_quat() for n in names]).reshape(-1, 4)
        return HumanFrame(position=sample.position, orientation=turn.as_quat(), heading=sample.heading,
                          velocity=sample.velocity, yaw_rate=sample.yaw_rate,
                          keypoints_world=turn.apply(posed.keypoints) + sample.position,
                          activity=sample.activity, body_shape=self.shape, appearance_seed=self.appearance_seed,
                          bone_names=names, bone_rotations=rotations)
