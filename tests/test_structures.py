"""Every structure runs; the run-up rule ignores splashes (issue 2, test 6)."""
import math

import numpy as np
import pytest

from isph import theory
from isph.diagnostics import runup, runup_from_profile, runup_particle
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


def _tongue(theta, dr, depth, tip):
    """Fluid particles filling a layer 3 dr thick along a face of angle theta up to the
    elevation ``tip`` above the bed, plus a wall line on the face; both continue 0.1 m below
    the origin (the toe), as the bed's water does in a flume."""
    t = np.array([math.cos(theta), math.sin(theta)])
    n = np.array([-math.sin(theta), math.cos(theta)])
    s_wall = np.arange(-0.1 + 0.5 * dr, 0.6, dr)
    pts, kinds = [], []
    for s in s_wall:
        pts.append(s * t - 0.5 * dr * n)
        kinds.append(WALL)
    for k in range(3):
        for s in np.arange(-0.1 + 0.5 * dr, tip / t[1], dr):
            pts.append(s * t + (k + 0.5) * dr * n)
            kinds.append(FLUID)
    pts = np.array(pts)
    return pts[:, 0], pts[:, 1], np.array(kinds, np.int8)


@pytest.mark.parametrize("theta", [math.atan(1.0), math.atan(4.0), 0.5 * math.pi])
def test_runup_rule_ignores_a_splash_above_the_tongue(theta):
    dr, depth, tip = 0.02, 0.2, 0.3  # tongue reaching 0.1 m above still water
    x, z, kind = _tongue(theta, dr, depth, tip)
    face = (np.zeros(2), np.array([math.cos(theta), math.sin(theta)]),
            np.array([-math.sin(theta), math.cos(theta)]), 0.6)
    r_clean = runup(face, x, z, kind, dr, 1.2 * dr, depth)
    # the wet stretch ends within one spacing of the last particle row
    assert abs(r_clean - (tip - depth)) < 1.0 * dr
    # a lone splashed particle 0.1 m further up the face, right on the measuring line
    s_splash = tip / math.sin(theta) + 0.1
    p = s_splash * face[1] + 0.5 * dr * face[2]
    r_splash = runup(face, np.append(x, p[0]), np.append(z, p[1]), np.append(kind, FLUID), dr,
                     1.2 * dr, depth)
    assert r_splash == pytest.approx(r_clean, abs=1e-12)
    # the highest-particle measure sees the tongue's top particle and ignores the lone drop
    fluid = kind == FLUID
    top = z[fluid][(np.c_[x, z][fluid] @ face[2]) <= 2 * dr].max() - depth
    rp = runup_particle(face, np.append(x, p[0]), np.append(z, p[1]), np.append(kind, FLUID),
                        dr, 1.2 * dr, depth)
    assert rp == pytest.approx(top, abs=1e-12)
    assert rp < s_splash * math.sin(theta) - depth - 0.05


def test_runup_profile_needs_connection_to_the_toe():
    s = np.arange(0, 1.0, 0.01)
    phi = np.where(s < 0.3, 1.0, 0.0)
    phi[60:65] = 1.0  # a detached wet patch higher up
    assert runup_from_profile(s, phi, (0.0, 1.0)) == pytest.approx(0.295, abs=0.006)


def test_flume_layout_rule():
    sc = scene(structure="1:1", wave={"amplitude": 0.06})
    flume = build_flume(sc)
    tail = theory.tail_length(0.06, 0.2)
    assert flume.crest_x == pytest.approx(tail, abs=sc.dr)
    assert flume.x_toe == pytest.approx(2 * tail, abs=2 * sc.dr)
    prop = build_flume(scene(structure="none", wave={"amplitude": 0.06}, t_end=1.0))
    assert prop.x_toe == pytest.approx(2 * tail + theory.celerity(0.06, 0.2) * 1.0, abs=2 * sc.dr)
