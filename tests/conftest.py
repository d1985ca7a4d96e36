import numpy as np
import pytest

from isph import scene_from_dict


@pytest.fixture
def rng():
    return np.random.default_rng(20121013)


def scene(**overrides):
    """A small valid scene with the given keys replaced."""
    raw = {"dr": 0.02, "depth": 0.2, "structure": "none", "t_end": 0.1, "dt": 0.001}
    raw.update(overrides)
    return scene_from_dict(raw)
