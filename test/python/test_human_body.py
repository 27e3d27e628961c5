"""The body library: skinning, keypoints, posing by directions, appearance."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from active_hpe.human import default_body_model
from active_hpe.human.appearance import body_colours
from active_hpe.human.poses import GESTURES, SEGMENT_END, aim_pose, rotation_between, walking
from active_hpe.keypoints import INDEX, NUM_KEYPOINTS

FACE_KEYPOINTS = [INDEX[n] for n in ("nose", "left_eye", "right_eye", "left_ear", "right_ear")]
JOINT_KEYPOINTS = [k for k in range(NUM_KEYPOINTS) if k not in FACE_KEYPOINTS]


@pytest.fixture(scope="module")
def body():
    return default_body_model()


def all_poses(body, shape):
    poses = {name: aim_pose(body, shape, make(0.3)) for name, make in GESTURES.items()}
    poses.update({f"walk_{p}": aim_pose(body, shape, walking(p)) for p in (0.0, 0.3, 0.6)})
    return poses


def winding_numbers(vertices, faces, points):
    """Generalised winding number of each point (1 inside a closed surface, 0 outside; robust to small holes)."""
    result = []
    for p in points:
        a, b, c = (vertices[faces[:, i]] - p for i in range(3))
        la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
        numerator = np.einsum("ij,ij->i", a, np.cross(b, c))
        denominator = la * lb * lc + np.einsum("ij,ij->i", a, b) * lc + np.einsum("ij,ij->i", b, c) * la \
            + np.einsum("ij,ij->i", c, a) * lb
        result.append(np.sum(2.0 * np.arctan2(numerator, denominator)) / (4.0 * np.pi))
    return np.array(result)


def test_assets_are_adult_bodies_on_the_ground(body):
    assert body.num_shapes >= 3
    for shape in range(body.num_shapes):
        rest = body.rest_vertices(shape)
        assert rest[:, 2].min() == pytest.approx(0.0, abs=1e-6)
        assert 1.5 < rest[:, 2].max() < 2.0                      # adult heights (m)
        pelvis = body.rest_bone_heads(shape)[body.bone_index["pelvis.L"]]
        assert np.allclose(pelvis[:2], 0.0, atol=1e-6)
        nose = body.regress_keypoints(rest)[INDEX["nose"]]
        assert nose[0] > 0.05                                    # faces +x
        assert body.regress_keypoints(rest)[INDEX["left_shoulder"], 1] > 0.1   # left is +y
    np.testing.assert_allclose(body.skin_weights.sum(axis=1), 1.0, atol=1e-5)


def test_skinning_is_deterministic_and_rest_pose_is_identity(body):
    np.testing.assert_allclose(body.pose(1, {}).vertices, body.rest_vertices(1), atol=1e-6)
    pose = aim_pose(body, 1, GESTURES["wave"](0.4))
    first, second = body.pose(1, pose), body.pose(1, pose)
    np.testing.assert_array_equal(first.vertices, second.vertices)
    np.testing.assert_array_equal(first.keypoints, second.keypoints)


def test_root_rotation_turns_the_whole_body_rigidly(body):
    turn = Rotation.from_euler("z", 70, degrees=True)
    posed = body.pose(0, {"root": turn}, grounded=False)
    root_head = body.rest_bone_heads(0)[body.bone_index["root"]]
    expected = turn.apply(body.rest_vertices(0) - root_head) + root_head
    np.testing.assert_allclose(posed.vertices, expected, atol=1e-9)
    expected_keypoints = turn.apply(body.regress_keypoints(body.rest_vertices(0)) - root_head) + root_head
    np.testing.assert_allclose(posed.keypoints, expected_keypoints, atol=1e-7)


def test_a_bent_elbow_moves_the_hand_and_not_the_other_arm(body):
    elbow = body.bone_index["lowerarm01.R"]
    bend = Rotation.from_euler("y", -90, degrees=True)
    posed = body.pose(0, {"lowerarm01.R": bend}, grounded=False)
    rest = body.rest_vertices(0)
    moved = np.linalg.norm(posed.vertices - rest, axis=1) > 1e-6
    hand = body.skin_bones[:, 0] == body.bone_index["wrist.R"]
    other_arm = (np.isin(body.skin_bones, [body.bone_index[b] for b in ("lowerarm01.L", "wrist.L")])
                 & (body.skin_weights > 0)).any(axis=1)
    assert moved[hand].all() and not moved[other_arm].any()
    # The wrist keypoint turned about the elbow joint by exactly the bend.
    head = body.rest_bone_heads(0)[elbow]
    wrist = INDEX["right_wrist"]
    rest_wrist = body.regress_keypoints(rest)[wrist]
    np.testing.assert_allclose(posed.keypoints[wrist], bend.apply(rest_wrist - head) + head, atol=0.02)


def test_posing_keeps_the_mesh_renderable(body):
    rest = body.rest_vertices(2)
    faces = body.faces
    rest_edges = np.linalg.norm(rest[faces[:, [1, 2, 0]]] - rest[faces], axis=2)
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    # Closed but for the eye and mouth openings the MakeHuman body has: few border edges, none shared by 3 faces.
    assert (counts == 1).sum() < 0.01 * len(counts) and counts.max() == 2
    for name, pose in all_poses(body, 2).items():
        posed = body.pose(2, pose).vertices
        assert np.all(np.isfinite(posed)), name
        posed_edges = np.linalg.norm(posed[faces[:, [1, 2, 0]]] - posed[faces], axis=2)
        stretch = posed_edges / rest_edges
        assert np.percentile(stretch, 99.9) < 2.5 and np.percentile(stretch, 0.1) > 0.3, name


def test_keypoints_lie_inside_the_body(body):
    for shape in range(body.num_shapes):
        for name, pose in [("rest", {})] + list(all_poses(body, shape).items())[:4]:
            posed = body.pose(shape, pose)
            inside = winding_numbers(posed.vertices, body.faces, posed.keypoints[JOINT_KEYPOINTS])
            assert np.all(inside > 0.5), (shape, name, inside)
            # Face keypoints are on the skin: within 2 cm of the mesh.
            nearest = [np.min(np.linalg.norm(posed.vertices - k, axis=1)) for k in posed.keypoints[FACE_KEYPOINTS]]
            assert max(nearest) < 0.02, (shape, name, nearest)


def test_winding_number_tells_inside_from_outside(body):
    rest = body.rest_vertices(0)
    w = winding_numbers(rest, body.faces, [[0.0, 0.0, 1.2], [0.0, 0.0, 2.5], [1.0, 0.0, 1.0]])
    assert w[0] == pytest.approx(1.0, abs=0.05) and abs(w[1]) < 0.05 and abs(w[2]) < 0.05


@pytest.mark.parametrize("bone,direction", [("upperarm01.R", (0.2, -0.9, 0.35)), ("lowerarm01.L", (0.4, -0.9, 0.3)),
                                            ("upperleg01.L", (0.9, 0.25, -0.35)), ("lowerleg01.R", (-0.3, -0.05, -0.95))])
def test_aimed_segments_point_where_asked(body, bone, direction):
    spec = GESTURES["stand"](0.0)
    spec.directions[bone] = direction
    posed = body.pose(3, aim_pose(body, 3, spec), grounded=False)
    segment = posed.bone_heads[body.bone_index[SEGMENT_END[bone]]] - posed.bone_heads[body.bone_index[bone]]
    np.testing.assert_allclose(segment / np.linalg.norm(segment), np.array(direction) / np.linalg.norm(direction),
                               atol=1e-9)


def test_rotation_between_handles_opposite_vectors():
    for a, b in [((1, 0, 0), (0, 1, 0)), ((0, 0, 1), (0, 0, -1)), ((1, 2, 3), (1, 2, 3))]:
        np.testing.assert_allclose(rotation_between(a, b).apply(np.array(a) / np.linalg.norm(a)),
                                   np.array(b) / np.linalg.norm(b), atol=1e-12)


def test_appearance_depends_only_on_the_seed(body):
    a, b, c = body_colours(body, 0, 7), body_colours(body, 0, 7), body_colours(body, 0, 8)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert a.shape == (body.num_vertices, 3) and a.min() >= 0.0 and a.max() <= 1.0


def test_clothes_stand_out_from_the_skin(body):
    from active_hpe.human.appearance import MIN_SHIRT_CONTRAST
    chest = body.skin_bones[:, 0] == body.bone_index["spine02"]
    hand = body.skin_bones[:, 0] == body.bone_index["wrist.R"]
    for seed in range(20):
        colours = body_colours(body, seed % body.num_shapes, seed)
        # Per-vertex shading noise is +-7 %, so compare medians.
        assert np.linalg.norm(np.median(colours[chest], axis=0) - np.median(colours[hand], axis=0)) \
            > 0.8 * MIN_SHIRT_CONTRAST
