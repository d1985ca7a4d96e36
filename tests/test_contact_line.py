"""The contact line in still water at dr = 0.01 m (issue 7, first bullet, its finer spacing).

On the 1:1 face the top fluid particle next to the face is short of support from the start
(the net vertical force on it is about a third of its weight at the first step at dr = 0.01 m),
sinks onto the face within 0.08 s and stays there: the no-penetration guard puts it back onto
the face at nearly every step (3690 of 4000 at dr = 0.01 m over 2 s). Sitting on the face,
half a spacing from the wall particles' centres, it oscillates along it with the water's
corner (about 0.3 s, +-1.5 mm, not decaying), and the run-up gauge leaves 0.1 dr.
``face_clearance: 0.25`` puts a particle that crossed a face back a quarter spacing in front
of it instead (README, "The contact line at dr = 0.01 m").
"""
import functools

import numpy as np
import pytest

import isph
from isph.scenes import build_flume

from conftest import scene


def test_the_guard_puts_a_crossing_particle_back_its_clearance_in_front_of_the_face():
    dr, clearance = 0.02, 0.25
    flume = build_flume(scene(structure="vertical", face_clearance=clearance))
    assert flume.clearance == clearance * dr
    # four particles: behind the bed moving down, behind the vertical face moving into it,
    # in front of the bed closer than the clearance, and one well inside
    x = np.array([0.5, flume.x_toe + 0.003, 0.7, 0.9])
    z = np.array([-0.004, 0.1, 0.001, 0.1])
    u = np.array([0.3, 0.2, 0.1, 0.1])
    w = np.array([-0.5, 0.05, -0.2, -0.2])
    moved = flume.keep_inside(x, z, u, w, np.ones(4, bool))
    assert moved == 2
    # put back a quarter spacing in front, the velocity into the face removed, the rest kept
    assert z[0] == pytest.approx(clearance * dr) and (u[0], w[0]) == (0.3, 0.0)
    assert x[1] == pytest.approx(flume.x_toe - clearance * dr) and u[1] == 0.0
    assert w[1] == pytest.approx(0.05)
    # a particle in front of a face is left where it is, even inside the clearance
    assert (x[2], z[2], w[2]) == (0.7, 0.001, -0.2) and (x[3], z[3]) == (0.9, 0.1)


def test_the_clearance_is_a_scene_key_with_its_range():
    assert scene().face_clearance == 0.0  # the default: onto the face, as before
    with pytest.raises(isph.SceneError, match="face_clearance.*0 <= face_clearance <= 0.5"):
        scene(face_clearance=0.6)


@functools.lru_cache(maxsize=None)
def _two_seconds(structure, dr, **keys):
    """The gauge's run-up [dr] over every output of 2 s of still water (d = 0.2 m, dt / dr =
    0.05 s/m, from the lattice) and the number of steps at which the guard put a particle
    back."""
    ds = isph.run_scene(scene(structure=structure, dr=dr, depth=0.2, t_end=2.0, dt=0.05 * dr,
                              **keys), threads=1)
    assert ds.attrs["status"] == "completed", ds.attrs["status_reason"]
    runup = ds["runup"].values / dr
    kept = int(np.count_nonzero(ds["n_kept_inside"].values))
    print(f"\n{structure}, dr = {dr}, {keys or 'the default'}: run-up {runup.min():+.3f} to "
          f"{runup.max():+.3f} dr, the guard at {kept} of {ds.sizes['step']} steps")
    return runup, kept


@pytest.mark.slow
def test_still_water_gauge_within_a_tenth_of_a_spacing_on_1_to_1_at_dr_0_01_with_the_clearance():
    # Issue 7's gauge bound at its finer spacing, every output (0.01 s) of 2 s, where the
    # default leaves it most (-0.153 to +0.137 dr). With face_clearance: 0.25 measured -0.093
    # to +0.057 dr (benchmarks/still_water_gauge_clearance.txt; there 2:1 reads up to +0.101
    # and 8:1 is as without it).
    runup, _ = _two_seconds("1:1", 0.01, face_clearance=0.25)
    assert np.abs(runup).max() < 0.1


@pytest.mark.slow
def test_the_1_to_1_corner_rides_the_face_without_the_clearance():
    # The default (the particle put back onto the face): the guard fires at nearly every step
    # and the gauge leaves the band; a quarter spacing in front, it fires a few dozen times
    # (25 of 4000 steps) and the particle stays off the face.
    runup, kept = _two_seconds("1:1", 0.01)
    _, kept_clear = _two_seconds("1:1", 0.01, face_clearance=0.25)
    assert np.abs(runup).max() > 0.1
    assert kept > 3000 and kept_clear < 200


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="at dr = 0.01 m the 8:1 gauge leaves 0.1 dr for 5 "
                   "outputs between 0.77 and 1.74 s (-0.130 dr), with or without the "
                   "clearance (issue 7, README \"The contact line at dr = 0.01 m\")")
def test_still_water_gauge_within_a_tenth_of_a_spacing_on_8_to_1_at_dr_0_01():
    runup, _ = _two_seconds("8:1", 0.01)
    assert np.abs(runup).max() < 0.1
