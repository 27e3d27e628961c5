"""hpe_node's parameters: config/hpe.yaml is valid, and bad parameters are refused by name."""

import os

import pytest
import yaml

from active_hpe.perception.node_config import HpeNodeConfig

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
MODEL = os.path.join(ROOT, "test", "data", "hpe", "known_poseerrnet.onnx")


def shipped_params():
    with open(os.path.join(ROOT, "config", "hpe.yaml")) as stream:
        params = yaml.safe_load(stream)
    params["model_path"] = MODEL
    return params


def test_the_shipped_configuration_is_valid_and_complete():
    config = HpeNodeConfig.from_params(shipped_params())
    assert config.backend == "blazepose" and config.backend_params()["static_image_mode"] is False
    pipeline = config.pipeline_config()
    assert pipeline.smoothing_window == config.smoothing_window
    names = {f for f in HpeNodeConfig.__dataclass_fields__} - {"model_path"}
    assert names == set(shipped_params()) - {"model_path"}, "config/hpe.yaml should list every parameter"


@pytest.mark.parametrize("name, value, message", [
    ("no_such_parameter", 1, "unknown parameter"),
    ("max_image_age", "0.2", "max_image_age must be a float"),
    ("max_image_age", 0.0, "max_image_age must be > 0"),
    ("smoothing_max_frames", 1.5, "smoothing_max_frames must be a int"),
    ("smoothing_window", -1.0, "smoothing_window"),
    ("backend", "openpose", "backend must be one of"),
    ("model_path", "/no/such/model.onnx", "model_path"),
    ("blazepose", "fast", "blazepose must be a dict"),
    ("use_human_state", 1, "use_human_state must be a bool"),
])
def test_bad_parameters_are_named(name, value, message):
    params = shipped_params()
    params[name] = value
    with pytest.raises(ValueError, match=message):
        HpeNodeConfig.from_params(params)


def test_integers_are_accepted_for_floats():
    params = shipped_params()
    params["max_image_age"] = 1
    assert HpeNodeConfig.from_params(params).max_image_age == 1.0
