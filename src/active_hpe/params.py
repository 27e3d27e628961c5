"""ROS private parameters -> a node's Config dataclass, refusing what makes no sense.

A node's Config is a dataclass whose field defaults say each parameter's type. An unknown key (a
typo that would silently use a default) or a value of the wrong type is a ValueError naming it;
ranges are the Config's own validate()'s business."""

from dataclasses import MISSING, fields


def dataclass_from_params(cls, params):
    """cls(**params) with every key known to cls and every value of its field's type (int accepted
    for float, bool never for int; a field with a default_factory takes a dict)."""
    known = {f.name: f for f in fields(cls)}
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise ValueError(f"unknown parameter(s) {unknown}; known: {sorted(known)}")
    values = {}
    for name, value in params.items():
        expected = dict if known[name].default_factory is not MISSING else type(known[name].default)
        if expected is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, expected) or (expected is int and isinstance(value, bool)):
            raise ValueError(f"parameter {name} must be a {expected.__name__}, got {value!r}")
        values[name] = value
    return cls(**values)
