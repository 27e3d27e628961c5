import math

import numpy as np
import pytest

from active_hpe.evaluation.viewing import goal_azimuths, view_of


def test_view_of_measures_the_camera_from_the_way_the_person_faces():
    # The person faces +y; a camera 3 m along -x is on their left, level with the pelvis.
    azimuth, elevation, distance = view_of((-3.0, 0.0, 1.0), (0.0, 0.0, 0.0), math.pi / 2)
    assert azimuth == pytest.approx(90.0) and elevation == pytest.approx(0.0) and distance == pytest.approx(3.0)



def test_goal_azimuths_sees_each_goal_from_the_person_of_its_time():
    # The person faces +x until t = 5, then +y; goals at (0, 4) (their left) and later at (4, 0).
    subject = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [5.0, 0.0, 0.0, 0.0, math.pi / 2]])
    nan = float("nan")
    plans = np.array([[1.0, 1, 5.0, 1.0, 3.0, 0.0, 4.0, 1.0, 0],
                      [2.0, 0, 5.0, 1.0, 3.0, nan, nan, nan, 0],   # no goal: left out
                      [6.0, 1, 5.0, 1.0, 3.0, 4.0, 0.0, 1.0, 0]])
    goals = goal_azimuths(plans, subject)
    np.testing.assert_allclose(goals, [[1.0, 90.0], [6.0, -90.0]], atol=1e-9)
    assert goal_azimuths(plans, np.zeros((0, 5))).shape == (0, 2)
