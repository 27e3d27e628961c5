"""Authoring poses by where limbs point, as the animator says it ("the right forearm across the face").

A pose is authored as world directions (human frame: x forward, y left, z up) of limb segments and
bends of the spine; `aim_pose` turns them into the local bone rotations of body.BodyModel, walking the
rig from the root so that every segment ends up pointing where it was asked to, whatever its parents do.
Segments: upper arm = shoulder -> elbow, forearm = elbow -> wrist, thigh = hip -> knee, shin =
knee -> ankle; other bones (foot, hand, spine, head) point from their head to their tail.
"""

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

SPINE = ("spine05", "spine04", "spine03", "spine02", "spine01")
NECK = ("neck01", "neck02", "neck03")
# Each of these bones is aimed along the segment from its head to the head of the named bone.
SEGMENT_END = {f"{bone}.{side}": f"{end}.{side}" for side in "LR" for bone, end in
               (("upperarm01", "lowerarm01"), ("lowerarm01", "wrist"),
                ("upperleg01", "lowerleg01"), ("lowerleg01", "foot"))}


def unit(vector):
    v = np.asarray(vector, dtype=np.float64)
    norm = np.linalg.norm(v)
    if not np.isfinite(norm) or norm < 1e-12:
        raise ValueError(f"a direction must be a non-zero finite vector, got {vector}")
    return v / norm


def rotation_between(a, b):
    """The smallest rotation that turns direction a into direction b."""
    a, b = unit(a), unit(b)
    axis = np.cross(a, b)
    sin, cos = np.linalg.norm(axis), float(np.dot(a, b))
    if sin < 1e-9:
        if cos > 0:
            return Rotation.identity()
        helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        return Rotation.from_rotvec(np.pi * unit(np.cross(a, helper)))
    return Rotation.from_rotvec(axis / sin * np.arctan2(sin, cos))


@dataclass
class PoseSpec:
    """What a pose asks for: segment directions, spine/neck bends and a turn of the torso."""
    directions: dict = field(default_factory=dict)   # bone name -> direction (human frame)
    spine_bend: tuple = (0.0, 0.0, 0.0)              # rotation vector (rad) spread over the spine bones
    neck_bend: tuple = (0.0, 0.0, 0.0)               # rotation vector (rad) spread over the neck bones


def segment_vector(body, shape, bone):
    """Rest-pose vector of the segment a bone is aimed along."""
    b = body.bone_index[bone]
    head = body.rest_bone_heads(shape)[b]
    if bone in SEGMENT_END:
        return body.rest_bone_heads(shape)[body.bone_index[SEGMENT_END[bone]]] - head
    return body.rest_bone_tails(shape)[b] - head


def aim_pose(body, shape, spec):
    """Local rotations {bone: Rotation} that realise a PoseSpec on one body shape."""
    pose = {}
    for group, bend in ((SPINE, spec.spine_bend), (NECK, spec.neck_bend)):
        if np.any(bend):
            for bone in group:
                pose[bone] = Rotation.from_rotvec(np.asarray(bend, dtype=np.float64) / len(group))
    unknown = set(spec.directions) - set(body.bone_index)
    if unknown:
        raise ValueError(f"unknown bones {sorted(unknown)}")
    global_rotations = {}
    for bone, parent in zip(body.bone_names, body.bone_parents):
        parent_rotation = global_rotations[body.bone_names[parent]] if parent >= 0 else Rotation.identity()
        local = pose.get(bone, Rotation.identity())
        if bone in spec.directions:
            current = (parent_rotation * local).apply(segment_vector(body, shape, bone))
            # Turn the segment in the world, then express that turn in the parent's frame.
            local = parent_rotation.inv() * rotation_between(current, spec.directions[bone]) * parent_rotation * local
            pose[bone] = local
        global_rotations[bone] = parent_rotation * local
    return pose


def _side_sign(side):
    return 1.0 if side == "L" else -1.0


def relaxed_arms():
    """Arms hanging beside the body, elbows slightly bent."""
    return PoseSpec({f"upperarm01.{s}": (0.03, 0.15 * _side_sign(s), -1.0) for s in "LR"} |
                    {f"lowerarm01.{s}": (0.25, 0.05 * _side_sign(s), -1.0) for s in "LR"})


def standing():
    return relaxed_arms()


def walking(phase, amplitude=1.0, lean=0.0):
    """The walk cycle at a phase in [0, 1) (0 = left heel strike); amplitude 0..1 scales the stride.

    Hip flexion, knee flexion and ankle follow the textbook gait curves; the arms swing against the legs.
    lean: sideways lean into a turn (rad, positive = towards the left).
    """
    directions = {}
    for side, offset in (("L", 0.0), ("R", 0.5)):
        p = (phase + offset) % 1.0
        hip = np.radians(7.5 + 17.5 * np.cos(2 * np.pi * p)) * amplitude
        # Knee: a small flexion while loading the leg, the big one in swing (peak ~ 60 deg at 72 %).
        knee = np.radians(5 + 12 * np.exp(-((p - 0.15) / 0.08) ** 2)
                          + 55 * np.exp(-(((p - 0.72 + 0.5) % 1.0 - 0.5) / 0.12) ** 2)) * amplitude
        sign = _side_sign(side)
        directions[f"upperleg01.{side}"] = (np.sin(hip), 0.03 * sign, -np.cos(hip))
        directions[f"lowerleg01.{side}"] = (np.sin(hip - knee), 0.0, -np.cos(hip - knee))
        # The arm swings forward when the opposite leg does.
        swing = -np.radians(18) * np.cos(2 * np.pi * p) * amplitude
        directions[f"upperarm01.{side}"] = (np.sin(swing), 0.15 * sign, -np.cos(swing))
        elbow = swing + np.radians(20 + 10 * amplitude)
        directions[f"lowerarm01.{side}"] = (np.sin(elbow), 0.05 * sign, -np.cos(elbow))
    return PoseSpec(directions, spine_bend=(-lean, np.radians(4) * amplitude, 0.0))   # +x rotation leans right


def raise_right_arm_over_face():
    spec = relaxed_arms()
    spec.directions.update({"upperarm01.R": (0.55, -0.3, 0.8), "lowerarm01.R": (0.15, 0.95, -0.1)})
    return spec


def wave(t, frequency=1.5):
    """The right hand waving above the shoulder; t in seconds."""
    spec = relaxed_arms()
    sway = 0.45 * np.sin(2 * np.pi * frequency * t)
    spec.directions.update({"upperarm01.R": (0.2, -0.9, 0.35), "lowerarm01.R": (0.15, -sway, 0.9)})
    return spec


def crouch():
    return PoseSpec({"upperleg01.L": (0.9, 0.25, -0.35), "upperleg01.R": (0.9, -0.25, -0.35),
                     "lowerleg01.L": (-0.3, 0.05, -0.95), "lowerleg01.R": (-0.3, -0.05, -0.95),
                     "upperarm01.L": (0.6, 0.2, -0.75), "upperarm01.R": (0.6, -0.2, -0.75),
                     "lowerarm01.L": (0.9, 0.05, -0.15), "lowerarm01.R": (0.9, -0.05, -0.15)},
                    spine_bend=(0.0, np.radians(30), 0.0), neck_bend=(0.0, -np.radians(20), 0.0))


def arms_crossed():
    return PoseSpec({"upperarm01.L": (0.3, 0.12, -0.95), "upperarm01.R": (0.3, -0.12, -0.95),
                     "lowerarm01.L": (0.4, -0.9, 0.3), "lowerarm01.R": (0.45, 0.9, 0.35)})


def point():
    """The right arm pointing ahead and to the right."""
    spec = relaxed_arms()
    spec.directions.update({"upperarm01.R": (0.85, -0.45, 0.25), "lowerarm01.R": (0.85, -0.45, 0.25)})
    return spec


def challenging():
    """The static pose of the `open` world: standing on the left leg, the right knee raised, the
    right forearm across the face and the left hand behind the back (self-occlusion from most sides)."""
    return PoseSpec({"upperleg01.R": (0.95, -0.1, -0.3), "lowerleg01.R": (0.1, -0.05, -1.0),
                     "upperarm01.R": (0.55, -0.3, 0.8), "lowerarm01.R": (0.15, 0.95, -0.1),
                     "upperarm01.L": (-0.45, 0.25, -0.85), "lowerarm01.L": (-0.2, -0.9, 0.4)},
                    spine_bend=(0.0, 0.0, np.radians(25)))


# Gestures and static poses by the names scenarios use; each takes the time into the gesture (s).
GESTURES = {
    "stand": lambda t: standing(),
    "raise_arm_over_face": lambda t: raise_right_arm_over_face(),
    "wave": wave,
    "crouch": lambda t: crouch(),
    "arms_crossed": lambda t: arms_crossed(),
    "point": lambda t: point(),
    "challenging": lambda t: challenging(),
}
