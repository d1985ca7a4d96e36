"""The simulation: time-step policy, stop criteria, diagnostics schedule, snapshots, progress.

The scheme itself is :func:`isph.step.advance`; this module owns the loop around it.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

from . import diagnostics, theory
from ._jit import set_threads
from .io import build_dataset
from .operators import FLUID, density_summation
from .neighbours import neighbour_list
from .kernels import SUPPORT
from .parameters import Scene, scene_from_dict
from .scenes import Flume, Particles, build_particles
from .step import Constants, Workspace, advance, reference_density


@dataclass
class Record:
    """What a run measured, filled in as it goes."""
    time: list = field(default_factory=list)
    crest_elevation: list = field(default_factory=list)
    crest_x: list = field(default_factory=list)
    runup: list = field(default_factory=list)
    runup_particle: list = field(default_factory=list)
    step_time: list = field(default_factory=list)
    dt: list = field(default_factory=list)
    ppe_iterations: list = field(default_factory=list)
    ppe_residual: list = field(default_factory=list)
    n_free_surface: list = field(default_factory=list)
    n_kept_inside: list = field(default_factory=list)
    snapshot_time: list = field(default_factory=list)
    snapshots: dict = field(default_factory=lambda: {k: [] for k in ("x", "z", "u", "w", "p", "rho")})
    status: str = "running"
    status_reason: str = ""
    n_steps: int = 0
    wall_time_s: float = 0.0


def constants_for(scene: Scene, mass: float) -> Constants:
    h = scene.h
    return Constants(h=h, eta=0.1 * h, mass=mass, mu=scene.density * scene.viscosity,
                     gravity=scene.gravity, beta=scene.beta,
                     rho_ref=reference_density(mass, scene.dr, h), ppe_solver=scene.ppe_solver,
                     ppe_rtol=scene.ppe_rtol, ppe_max_iter=scene.ppe_max_iter,
                     corrected_surface_gradient=scene.free_surface_gradient == "corrected",
                     density_relaxation=scene.density_relaxation)


def crest_gauges(flume: Flume) -> np.ndarray:
    """Gauge positions for the crest: every dr/2 over the flat part of the flume [m]."""
    dr = flume.dr
    return np.arange(0.5 * dr, flume.x_toe - 0.25 * dr, 0.5 * dr)


def time_step(scene: Scene, state: Particles) -> float:
    """Fixed dt, or the Courant limit of Eq. 20, dt = C dr / u_max, capped at dt_max [s]."""
    if scene.dt != "cfl":
        return float(scene.dt)
    fluid = state.kind == FLUID
    umax = float(np.sqrt(state.u[fluid] ** 2 + state.w[fluid] ** 2).max(initial=0.0))
    return scene.dt_max if umax == 0 else min(scene.dt_max, scene.cfl * scene.dr / umax)


class Progress:
    """Prints simulated time, steps per second and time left, at most every ``every`` s."""

    def __init__(self, t_end, stream=sys.stderr, every=2.0, label=""):
        self.t_end, self.stream, self.every, self.label = t_end, stream, every, label
        self.t0 = self.last = time.perf_counter()
        self.steps_at_last = 0

    def __call__(self, t, n_steps, force=False):
        now = time.perf_counter()
        if not force and now - self.last < self.every:
            return
        rate = (n_steps - self.steps_at_last) / max(now - self.last, 1e-9)
        elapsed = now - self.t0
        left = elapsed * (self.t_end - t) / t if t > 0 else math.nan
        self.stream.write(f"{self.label}t = {t:7.3f} / {self.t_end:.3f} s | step {n_steps:6d} | "
                          f"{rate:6.1f} steps/s | elapsed {elapsed:6.0f} s | left {left:6.0f} s\n")
        self.stream.flush()
        self.last, self.steps_at_last = now, n_steps


def _measure(rec: Record, t, state, flume, scene, gauges, face):
    eta, xc = diagnostics.crest(gauges, state.x, state.z, state.kind, scene.dr, scene.h, scene.depth)
    rec.time.append(t)
    rec.crest_elevation.append(eta)
    rec.crest_x.append(xc)
    if face is not None:
        rec.runup.append(diagnostics.runup(face, state.x, state.z, state.kind, scene.dr, scene.h,
                                           scene.depth))
        rec.runup_particle.append(diagnostics.runup_particle(face, state.x, state.z, state.kind,
                                                             scene.dr, scene.h, scene.depth))


def _snapshot(rec: Record, t, state):
    rec.snapshot_time.append(t)
    for k in ("x", "z", "u", "w", "p", "rho"):
        rec.snapshots[k].append(np.array(getattr(state, k), dtype=np.float64))


def simulate(scene: Scene, progress: Progress | None = None):
    """Run a validated scene to t_end or until a check fails.

    Returns (Record, Particles, Flume). A failed check sets ``status = "diverged"`` and a
    ``status_reason`` naming the step, time, check and why; what was measured up to then is
    kept, and the state that failed is added as a last snapshot.
    """
    wall0 = time.perf_counter()
    state, flume = build_particles(scene)
    c = constants_for(scene, state.mass)
    start, index = neighbour_list(state.x, state.z, SUPPORT * c.h)
    state.rho = density_summation(state.x, state.z, start, index, c.mass, c.h)
    gauges = crest_gauges(flume)
    face = flume.runup_face()
    speed_limit = 10.0 * theory.celerity(scene.amplitude, scene.depth, scene.gravity)
    rec = Record()
    out_times = np.arange(0.0, scene.t_end + 0.5 * scene.output_interval, scene.output_interval)
    out_times = out_times[out_times <= scene.t_end + 1e-9]
    snaps = list(scene.snapshots)
    t, n = 0.0, 0
    next_out = 1
    _measure(rec, t, state, flume, scene, gauges, face)
    while snaps and snaps[0] <= 0.0:
        _snapshot(rec, t, state)
        snaps.pop(0)
    rec.status = "completed"
    work = Workspace()  # solver memory carried from step to step (part of a checkpoint)
    while t < scene.t_end - 1e-9:
        dt = min(time_step(scene, state), scene.t_end - t)
        report = advance(state, c, dt, flume, work)
        t += dt
        n += 1
        rec.step_time.append(t)
        rec.dt.append(dt)
        rec.ppe_iterations.append(report.ppe_iterations)
        rec.ppe_residual.append(report.ppe_residual)
        rec.n_free_surface.append(report.n_free_surface)
        rec.n_kept_inside.append(report.n_kept_inside)
        failed = None
        if not report.ppe_converged:
            failed = ("PPE not converging",
                      f"relative residual {report.ppe_residual:.3g} after {report.ppe_iterations} "
                      f"iterations (tolerance {scene.ppe_rtol:g})")
        if failed is None:
            failed = diagnostics.blow_up_check(state.x, state.z, state.u, state.w, state.p,
                                               state.kind, flume, speed_limit)
        if failed is not None:
            rec.status = "diverged"
            rec.status_reason = f"step {n}, t = {t:.6g} s, check '{failed[0]}': {failed[1]}"
            _snapshot(rec, t, state)  # the state that failed the check, for diagnosis
            break
        while next_out < len(out_times) and t >= out_times[next_out] - 0.5 * dt:
            _measure(rec, t, state, flume, scene, gauges, face)
            next_out += 1
        while snaps and t >= snaps[0] - 0.5 * dt:
            _snapshot(rec, t, state)
            snaps.pop(0)
        if progress is not None:
            progress(t, n)
    if progress is not None:
        progress(t, n, force=True)
    rec.n_steps = n
    rec.wall_time_s = time.perf_counter() - wall0
    return rec, state, flume


def run_scene(scene, threads: int | None = None, progress: bool | Progress = False):
    """Run a scene (a :class:`Scene`, or a mapping as in a scene file) and return its
    results as an ``xarray.Dataset`` in the netCDF layout described in the README."""
    if not isinstance(scene, Scene):
        scene = scene_from_dict(scene)
    set_threads(threads)
    if progress is True:
        progress = Progress(scene.t_end)
    rec, state, flume = simulate(scene, progress or None)
    return build_dataset(scene, flume, state, rec)


def run_to_file(scene, path, threads: int | None = None, log=sys.stderr) -> str:
    """Run a scene and write its netCDF file (atomically); progress and a summary go to
    ``log``. Returns the run's status ("completed" or "diverged"): a diverged run is a result,
    not an error, and its file is written all the same."""
    from .io import write_netcdf

    if not isinstance(scene, Scene):
        scene = scene_from_dict(scene)
    ds = run_scene(scene, threads=threads, progress=Progress(scene.t_end, stream=log, every=10.0))
    write_netcdf(ds, path)
    log.write(f"{ds.attrs['status']}: {ds.attrs['n_steps']} steps, {ds.attrs['n_particles']} "
              f"particles, {ds.attrs['wall_time_s']:.1f} s; {ds.attrs['status_reason']}\n")
    return ds.attrs["status"]
