"""The paper's figures from the gathered results (matplotlib, PNG and PDF)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import theory  # noqa: E402
from .io import read_netcdf  # noqa: E402

SLOPE_STYLE = {"1:1": ("o", "C0"), "2:1": ("s", "C1"), "4:1": ("^", "C2"), "8:1": ("D", "C3"),
               "vertical": ("v", "C4")}


def _save(fig, stem):
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(stem.with_suffix(".png"), dpi=150, bbox_inches="tight")
    fig.savefig(stem.with_suffix(".pdf"), bbox_inches="tight")
    plt.close(fig)


def fig1(timestep, stem):
    """Surface profiles against Eq. 21 for each time step, with the particles, from the
    gathered time-step file (results/timestep.nc, :func:`isph.study.gather_timestep`)."""
    n = timestep.sizes["dt"]
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.8 * n), squeeze=False, layout="constrained")
    a, d = timestep.attrs["amplitude_m"], timestep.attrs["depth_m"]
    t = timestep.attrs["profile_time_s"]
    gx = timestep.gauge_x.values
    for k, ax in enumerate(axes[:, 0]):
        dt, status = float(timestep.dt[k]), str(timestep.status.values[k])
        title = f"dt = {dt:g} s, t = {t:.2f} s ({status})"
        ax.set_title(title)
        if not timestep.has_profile.values[k]:
            ax.text(0.5, 0.5, f"no profile at t = {t:g} s: run {status}\n"
                    f"{timestep.status_reason.values[k]}", transform=ax.transAxes, ha="center",
                    va="center", fontsize=8, wrap=True)
            continue
        ax.plot(timestep.fluid_x.values[k], timestep.fluid_z.values[k] - d, ".", ms=1.5,
                color="0.6", label="fluid particles")
        ax.plot(gx, timestep.surface_elevation.values[k], color="C0", lw=1.5,
                label="ISPH surface (fluid fraction 1/2)")
        ax.plot(gx, timestep.theory_surface_elevation.values, "k--", lw=1.2, label="Eq. 21")
        ax.set_ylim(-0.06, a * 1.6)
        ax.set_ylabel("elevation above still water [m]")
    axes[-1, 0].set_xlabel("x [m]")
    axes[0, 0].legend(loc="upper left", fontsize=8)
    fig.suptitle(f"Fig. 1: solitary wave a/d = {a / d:.2g}, d = {d:g} m, "
                 f"dr = {timestep.attrs['dr_m']:g} m; particles below the surface line, "
                 f"elevation above still water")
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


# Each figure and the gathered file it is drawn from (results/<file>).
FIGURE_SOURCES = {"fig1": "timestep.nc", "fig2": "convergence.nc", "fig4": "runup.nc",
                  "fig6": "runup.nc"}
_DRAW = {"fig1": fig1, "fig2": fig2, "fig4": fig4, "fig6": fig6}


def draw_figures(sources: dict, out_dir, figures=None) -> list[Path]:
    """Draw ``figures`` (default: all of FIGURE_SOURCES) into ``out_dir`` as PNG and PDF from
    the gathered files, ``sources`` mapping a file name of FIGURE_SOURCES (e.g. "runup.nc")
    to its path. Reads nothing else, so it runs on a fresh clone. Returns the PNGs written."""
    out_dir = Path(out_dir)
    figures = list(FIGURE_SOURCES) if figures is None else list(figures)
    opened, written = {}, []
    for name in figures:
        source = FIGURE_SOURCES[name]
        if source not in opened:
            opened[source] = read_netcdf(sources[source])
        _DRAW[name](opened[source], out_dir / name)
        written.append(out_dir / f"{name}.png")
    return written
