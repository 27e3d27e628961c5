import math

import pytest

from active_hpe.reliability.flight_check import flight_safety
from active_hpe.world import World

# One trunk of radius 0.3 m at (5, 0), 6 m tall.
WORLD = World.from_trunks([[5.0, 0.0, 0.3, 6.0]])


def test_a_flight_clear_of_the_trunk_is_collision_free():
    safety = flight_safety([[0.0, 0.0, 1.5], [4.0, 0.0, 1.5]], WORLD, collision_radius=0.25)
    assert safety.collision_free
    assert safety.samples == 2 and safety.colliding_samples == 0
    assert safety.min_clearance_m == pytest.approx(0.7)


def test_positions_within_the_radius_of_a_surface_collide():
    # 0.2 m from the bark, then inside the trunk, then above its top.
    safety = flight_safety([[4.5, 0.0, 1.0], [5.0, 0.1, 2.0], [5.0, 0.0, 7.0]], WORLD, collision_radius=0.25)
    assert not safety.collision_free
    assert safety.colliding_samples == 2
    assert safety.min_clearance_m < 0


def test_no_positions_is_not_a_safe_flight():
    safety = flight_safety([], WORLD, collision_radius=0.25)
    assert not safety.collision_free and math.isnan(safety.min_clearance_m)


def test_the_collision_radius_must_be_positive():
    with pytest.raises(ValueError, match="collision_radius"):
        flight_safety([[0.0, 0.0, 1.0]], WORLD, collision_radius=0.0)
