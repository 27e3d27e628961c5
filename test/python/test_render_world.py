"""The world description loader (format version 1 of src/sim/README.md)."""

import numpy as np
import pytest

from active_hpe.world import Ground, World, load_world

DESCRIPTION = """format_version: 1
world: dense
seed: 3
frame_id: world
ground: {size_x: 30.000000, size_y: 20.000000, z: 0.000000}
trunks: [[1.000000, 2.000000, 0.200000, 5.000000], [-3.500000, 4.000000, 0.300000, 6.500000]]
canopies: [[1.000000, 2.000000, 5.000000, 1.200000]]
person_start: [0.000000, 0.000000, 1.570796]
person_path: [[0.000000, 0.000000], [8.000000, 0.000000]]
path_half_width: 1.500000
clearing_radius: 3.000000
drone_start: [-5.000000, 0.000000, 1.500000, 0.000000]
octomap: world.bt
octomap_resolution: 0.100000
a_key_from_the_future: 42
"""


def test_loads_every_documented_field(tmp_path):
    path = tmp_path / "world.yaml"
    path.write_text(DESCRIPTION)
    world = load_world(str(path))
    np.testing.assert_array_equal(world.trunks, [[1.0, 2.0, 0.2, 5.0], [-3.5, 4.0, 0.3, 6.5]])
    np.testing.assert_array_equal(world.canopies, [[1.0, 2.0, 5.0, 1.2]])
    assert world.ground == Ground(size_x=30.0, size_y=20.0, z=0.0)
    assert world.person_start == pytest.approx((0.0, 0.0, 1.570796))
    assert world.person_path == (0.0, 0.0, 8.0, 0.0)
    assert (world.path_half_width, world.clearing_radius, world.octomap_resolution) == (1.5, 3.0, 0.1)
    assert world.drone_start == (-5.0, 0.0, 1.5, 0.0)
    assert world.octomap_path == str(tmp_path / "world.bt")
    assert (world.name, world.seed) == ("dense", 3)


def test_missing_keys_take_defaults(tmp_path):
    path = tmp_path / "bare.yaml"
    path.write_text("trunks: [[0, 0, 0.2, 4]]\n")
    world = load_world(str(path))
    assert world.trunks.shape == (1, 4) and world.canopies.shape == (0, 4)
    assert world.person_start is None and world.octomap_path is None and world.ground == Ground()


@pytest.mark.parametrize("text, field", [
    ("trunks: [[0, 0, 0.2]]", "trunks"),
    ("trunks: [[0, 0, -0.2, 4]]", "trunks"),
    ("canopies: [[0, 0, 4, 0]]", "canopies"),
    ("ground: {size_x: -1}", "size_x"),
    ("person_start: [0, 0]", "person_start"),
    ("format_version: 2", "format_version"),
    ("- just a list", "mapping"),
    ("trunks: [[0, 0, .nan, 4]]", "trunks"),
])
def test_bad_descriptions_name_the_file_and_field(tmp_path, text, field):
    path = tmp_path / "bad.yaml"
    path.write_text(text + "\n")
    with pytest.raises(ValueError) as error:
        load_world(str(path))
    assert "bad.yaml" in str(error.value) and field in str(error.value)


def test_from_trunks_for_tests():
    world = World.from_trunks([(1, 2, 0.3, 4)], canopies=[(1, 2, 4, 1)], person_start=(0, 0, 0))
    assert world.trunks.shape == (1, 4) and world.canopies.shape == (1, 4)
    assert World().trunks.shape == (0, 4)
    with pytest.raises(ValueError):
        World.from_trunks([(1, 2, 0.0, 4)])
