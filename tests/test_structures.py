"""Every structure runs; the run-up rule ignores splashes (issue 2, test 6)."""

import numpy as np
import pytest

from isph import theory
from isph.operators import DUMMY, FLUID, WALL
from isph.parameters import STRUCTURES
from isph.scenes import build_flume, build_particles
from isph.simulation import simulate

from conftest import scene


@pytest.mark.parametrize("structure", STRUCTURES)
def test_each_structure_runs_twenty_steps(structure):
    sc = scene(structure=structure, wave={"amplitude": 0.06}, t_end=0.02, snapshots=[0.02])
    rec, state, flume = simulate(sc)
    assert rec.status == "completed", rec.status_reason
    assert rec.n_steps == 20
    for name in ("x", "z", "u", "w", "p"):
        assert np.all(np.isfinite(getattr(state, name)))
    assert np.all(np.isfinite(rec.crest_elevation))
    if structure != "none":
        assert np.all(np.isfinite(rec.runup))
    # the water has felt gravity and pressure: some fluid moves, no wall does
    fluid = state.kind == FLUID
    assert np.abs(state.w[fluid]).max() > 0
    assert np.all(state.u[~fluid] == 0) and np.all(state.w[~fluid] == 0)


@pytest.mark.parametrize("structure", ["1:1", "2:1", "4:1", "8:1", "vertical"])
def test_walls_and_dummies_line_the_faces(structure):
    sc = scene(structure=structure, wave={"amplitude": 0.06})
    particles, flume = build_particles(sc)
    solid = particles.kind != FLUID
    sd = flume.signed_distance(particles.x, particles.z)
    assert np.all(sd[solid] < 0)                       # solids inside the solid
    assert np.all(sd[~solid] >= 0.4 * sc.dr)           # fluid clear of the faces
    walls = particles.kind == WALL
    dist = flume.polyline_distance(particles.x[walls], particles.z[walls])
    assert np.all(dist < 1.0 * sc.dr)
    dummies = np.flatnonzero(particles.kind == DUMMY)
    assert np.all(particles.kind[particles.parent[dummies]] == WALL)


def test_flume_layout_rule():
    sc = scene(structure="1:1", wave={"amplitude": 0.06})
    flume = build_flume(sc)
    tail = theory.tail_length(0.06, 0.2)
    assert flume.crest_x == pytest.approx(tail, abs=sc.dr)
    assert flume.x_toe == pytest.approx(2 * tail, abs=2 * sc.dr)
    prop = build_flume(scene(structure="none", wave={"amplitude": 0.06}, t_end=1.0))
    assert prop.x_toe == pytest.approx(2 * tail + theory.celerity(0.06, 0.2) * 1.0, abs=2 * sc.dr)
