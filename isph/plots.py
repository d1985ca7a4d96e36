"""The paper's figures from the gathered results (matplotlib, PNG and PDF)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import theory  # noqa: E402
from .diagnostics import surface_elevation  # noqa: E402
from .io import read_netcdf  # noqa: E402

SLOPE_STYLE = {"1:1": ("o", "C0"), "2:1": ("s", "C1"), "4:1": ("^", "C2"), "8:1": ("D", "C3"),
               "vertical": ("v", "C4")}


def _save(fig, stem):
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(stem.with_suffix(".png"), dpi=150, bbox_inches="tight")
    fig.savefig(stem.with_suffix(".pdf"), bbox_inches="tight")
    plt.close(fig)


def fig1(paths, stem, profile_time):
    """Surface profiles against Eq. 21 at dr = 0.01 m for each time step, with the particles."""
    runs = [read_netcdf(p) for p in paths]
    fig, axes = plt.subplots(len(runs), 1, figsize=(9, 2.8 * len(runs)), squeeze=False,
                             layout="constrained")
    for ax, run in zip(axes[:, 0], runs):
        a, d = run.attrs["scene_wave_amplitude"], run.attrs["scene_depth"]
        dr, h = run.attrs["scene_dr"], run.attrs["scene_dr"] * run.attrs["scene_h_over_dr"]
        dt = run.attrs["scene_dt"]
        k = int(np.argmin(np.abs(run.snapshot_time.values - profile_time)))
        t = float(run.snapshot_time[k])
        fluid = run.kind.values == 0
        x, z = run.x.values[k], run.z.values[k]
        title = f"dt = {dt:g} s, t = {t:.2f} s ({run.attrs['status']})"
        if abs(t - profile_time) > 1e-6 or not np.all(np.isfinite(x[fluid])):
            ax.text(0.5, 0.5, f"no profile at t = {profile_time:g} s: run {run.attrs['status']}\n"
                    f"{run.attrs['status_reason']}", transform=ax.transAxes, ha="center",
                    va="center", fontsize=8, wrap=True)
            ax.set_title(title)
            continue
        x0 = run.attrs["flume_initial_crest_x"]
        gx = np.linspace(0.0, run.attrs["flume_toe_x"], 800)
        ax.plot(x[fluid], z[fluid] - d, ".", ms=1.5, color="0.6", label="fluid particles")
        eta = surface_elevation(gx, x, z, run.kind.values, dr, h, d)
        ax.plot(gx, eta, color="C0", lw=1.5, label="ISPH surface (fluid fraction 1/2)")
        ax.plot(gx, theory.surface(gx, t, a, d, x0=x0), "k--", lw=1.2, label="Eq. 21")
        ax.set_ylim(-0.06, a * 1.6)
        ax.set_ylabel("elevation above still water [m]")
        ax.set_title(title)
    axes[-1, 0].set_xlabel("x [m]")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    r0 = runs[0].attrs
    fig.suptitle(f"Fig. 1: solitary wave a/d = {r0['scene_wave_amplitude'] / r0['scene_depth']:.2g}, "
                 f"d = {r0['scene_depth']:g} m, dr = {r0['scene_dr']:g} m; particles below the "
                 f"surface line, elevation above still water")
    _save(fig, stem)


def fig2(conv, stem):
    """Crest height along propagation against the analytic a, per particle spacing."""
    fig, ax = plt.subplots(figsize=(7, 4))
    a = conv.attrs["amplitude_m"]
    for k, dr in enumerate(conv.dr.values):
        ax.plot(conv.time, conv.crest_elevation[k], label=(f"dr = {dr:g} m: E mean {float(conv.error_mean[k]):.1%}, "
                                                           f"max {float(conv.error_max[k]):.1%}"
                                                           f" ({conv.status.values[k]})"))
    ax.axhline(a, color="k", ls="--", label=f"analytic a = {a:g} m")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("crest elevation above still water H [m]")
    ax.set_ylim(0.0, 1.5 * a)
    ax.set_title(f"Fig. 2: wave height along propagation (order n = "
                 f"{conv.attrs['order_from_mean_error']:.2f} from the mean errors)")
    ax.legend(fontsize=8, loc="lower right")
    _save(fig, stem)


def _runup_points(ax, runup, mask):
    for s in np.unique(runup.slope.values[mask]):
        m = mask & (runup.slope.values == s)
        done = m & (runup.status.values == "completed")
        bad = m & (runup.status.values != "completed")
        marker, color = SLOPE_STYLE[s]
        ax.plot(runup.a_over_d[done], runup.runup_over_d[done], marker, color=color, ls="none",
                label=f"ISPH {s}")
        if bad.any():
            ax.plot(runup.a_over_d[bad], runup.runup_over_d[bad], marker, mfc="none", color=color,
                    ls="none", label=f"ISPH {s}, diverged (run-up until then)")


def fig4(runup, stem):
    """R/d against a/d on the 45 degree slope, with Hall & Watts (Eq. 24)."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    s = np.linspace(0.05, 0.45, 100)
    ax.plot(s, theory.hall_watts(s), "k-", label="Hall & Watts (1953), Eq. 24")
    ax.plot(s, theory.paper_runup_fit(s), "k--", lw=1, label="the paper's fit, Eq. 25 (all slopes)")
    _runup_points(ax, runup, runup.slope_deg.values == 45.0)
    m = runup.slope_deg.values == 45.0
    if "runup_particle_over_d" in runup:
        ax.plot(runup.a_over_d[m], runup.runup_particle_over_d[m], "x", color="C0", ls="none",
                label="ISPH 1:1, highest connected particle")
    ax.set_xlabel("relative amplitude a/d [-]")
    ax.set_ylabel("relative run-up R/d [-]")
    ax.set_title("Fig. 4: run-up on a 1:1 (45 degree) slope")
    ax.legend(fontsize=8)
    _save(fig, stem)


def fig6(runup, stem):
    """R/d against a/d for all slopes, with the fitted curve and the paper's Eq. 25."""
    fig, ax = plt.subplots(figsize=(6.5, 4.8))
    s = np.linspace(0.05, 0.45, 100)
    c2, c1, c0 = runup.fit_coefficient.values
    ax.plot(s, theory.paper_runup_fit(s), "k--", label="paper, Eq. 25: 2.95, 1.11, 0.05")
    if np.all(np.isfinite([c2, c1, c0])):
        ax.plot(s, c2 * s ** 2 + c1 * s + c0, "k-",
                label=f"this study's fit: {c2:.2f}, {c1:.2f}, {c0:.2f}")
    _runup_points(ax, runup, np.ones(runup.sizes["case"], bool))
    ax.set_xlabel("relative amplitude a/d [-]")
    ax.set_ylabel("relative run-up R/d [-]")
    ax.set_title("Fig. 6: run-up on steep slopes, R/d = c2 (a/d)^2 + c1 (a/d) + c0")
    ax.legend(fontsize=7)
    _save(fig, stem)
