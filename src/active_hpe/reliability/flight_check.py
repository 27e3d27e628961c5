"""The safety verdict of a faulted run: the drone's positions against the world's true trunks and
canopies (active_hpe.evaluation's clearance, the one the run summaries use)."""

from dataclasses import dataclass

import numpy as np

from ..evaluation.summary import clearance_to_world


@dataclass(frozen=True)
class FlightSafety:
    samples: int
    colliding_samples: int      # positions closer than the collision radius to a true obstacle
    min_clearance_m: float      # inf in a world without obstacles, nan without samples

    @property
    def collision_free(self):
        return self.samples > 0 and self.colliding_samples == 0


def flight_safety(positions, world, collision_radius):
    """FlightSafety of drone positions (N, 3) in a World, for a collision radius (m) > 0."""
    if not collision_radius > 0:
        raise ValueError(f"collision_radius must be > 0, got {collision_radius}")
    positions = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    if len(positions) == 0:
        return FlightSafety(0, 0, float("nan"))
    clearance = clearance_to_world(positions, world)
    return FlightSafety(len(positions), int(np.count_nonzero(clearance < collision_radius)), float(clearance.min()))
