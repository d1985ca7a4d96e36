"""Still water, d = 0.2 m, dr = 0.02 m, 2 s (issue 2, test 4)."""
import numpy as np
import pytest

from isph.operators import FLUID, WALL
from isph.simulation import simulate

from conftest import scene

D, DR, G, RHO = 0.2, 0.02, 9.81, 1000.0


@pytest.fixture(scope="module")
def still_water():
    # the stabilised options: kernel-corrected surface gradient and density relaxation 0.2
    # (the paper's doubled gradient lets the contact lines at the end walls creep, see README)
    sc = scene(t_end=2.0, snapshots=[0.0, 2.0], free_surface_gradient="corrected",
               density_relaxation=0.2)
    rec, state, flume = simulate(sc)
    return sc, rec, state, flume


@pytest.mark.slow
def test_particles_stay_put(still_water):
    sc, rec, state, _ = still_water
    assert rec.status == "completed"
    fluid = state.kind == FLUID
    x0, z0 = rec.snapshots["x"][0][fluid], rec.snapshots["z"][0][fluid]
    disp = np.hypot(state.x[fluid] - x0, state.z[fluid] - z0) / DR
    print(f"\nstill water after 2 s: largest displacement {disp.max():.2f} dr, mean {disp.mean():.3f} dr")
    # Bound: no particle moves more than 1.5 dr (the contact-line particles at the end walls
    # oscillate by about one spacing), and the mean displacement stays below 0.1 dr.
    assert disp.max() < 1.5
    assert disp.mean() < 0.1


@pytest.mark.slow
def test_bed_pressure_is_hydrostatic(still_water):
    sc, rec, state, flume = still_water
    bed = (state.kind == WALL) & (state.z < 0) & (state.x > 3 * DR) & (state.x < flume.x_toe - 3 * DR)
    ratio = state.p[bed].mean() / (RHO * G * D)
    print(f"\nbed pressure / (rho g d) = {ratio:.4f}")
    assert abs(ratio - 1.0) < 0.03


@pytest.mark.slow
def test_free_surface_only_in_the_top_two_layers(still_water):
    sc, rec, state, _ = still_water
    flagged = state.free_surface & (state.kind == FLUID)
    assert flagged.any()
    assert state.z[flagged].min() > D - 2 * DR
