"""Blow-up checks (issue 9): a NaN or infinity in any state array, or a fluid particle out
of the flume, stops the run as diverged with the check that fired, and the file is written."""
import math
import os

import numpy as np
import pytest

import isph.simulation
from isph.io import read_netcdf
from isph.simulation import run_to_file

SCENE = {"dr": 0.04, "depth": 0.2, "wave": {"amplitude": 0.06}, "structure": "1:1",
         "t_end": 0.05, "dt": 0.002, "output_interval": 0.01, "flume_length": 1.6}
POISON_AT = 4  # the step after which one value is spoiled


def poisoned_advance(array, value, where="fluid"):
    real = isph.simulation.advance
    count = {"steps": 0}

    def advance(state, *args, **kwargs):
        report = real(state, *args, **kwargs)
        count["steps"] += 1
        if count["steps"] == POISON_AT:
            k = int(np.flatnonzero(state.kind == 0)[7]) if where == "fluid" else \
                int(np.flatnonzero(state.kind != 0)[3])
            getattr(state, array)[k] = value
        return report
    return advance


CASES = [(name, value, "fluid", "non-finite values", f"non-finite {name}")
         for name in ("x", "z", "u", "w", "p", "rho") for value in (math.nan, math.inf)]
CASES += [("p", -math.inf, "solid", "non-finite values", "non-finite p"),
          ("x", -1.0, "fluid", "particle left the flume", "outside the flume"),
          ("z", 50.0, "fluid", "particle left the flume", "outside the flume"),
          ("x", 40.0, "fluid", "particle left the flume", "outside the flume")]


@pytest.mark.parametrize("array, value, where, check, why", CASES)
def test_injected_fault_stops_the_run_with_its_check(tmp_path, monkeypatch, array, value,
                                                      where, check, why):
    monkeypatch.setattr(isph.simulation, "advance", poisoned_advance(array, value, where))
    out = tmp_path / "run.nc"
    with open(os.devnull, "w") as log:
        status = run_to_file(SCENE, out, threads=1, log=log, progress=False)
    assert status == "diverged"
    ds = read_netcdf(out)
    assert ds.attrs["status"] == "diverged"
    reason = ds.attrs["status_reason"]
    assert f"step {POISON_AT}," in reason and f"check '{check}'" in reason and why in reason, reason
    assert ds.sizes["step"] == POISON_AT
    assert ds.sizes["snapshot_time"] == 1  # the state that failed, for diagnosis


def test_sound_run_is_not_stopped(tmp_path):
    out = tmp_path / "run.nc"
    with open(os.devnull, "w") as log:
        assert run_to_file(SCENE, out, threads=1, log=log, progress=False) == "completed"
    assert read_netcdf(out).sizes["step"] == 25
