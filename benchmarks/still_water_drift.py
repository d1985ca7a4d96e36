"""Where still water drifts: the displacement of every fluid particle over 10 s in the flat
flume of the still-water tests (d = 0.2 m, dr = 0.02 m, one thread), for the paper's scheme
and for the stabilised options, drawn to true scale. Writes benchmarks/still_water_drift.png
and prints, per scheme, the largest and mean displacement and how many top-row particles are
still flagged as free surface at the end.

    python benchmarks/still_water_drift.py [--t-end 10] [--out benchmarks/still_water_drift.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from isph import scene_from_dict  # noqa: E402
from isph._jit import set_threads  # noqa: E402
from isph.operators import FLUID  # noqa: E402
from isph.simulation import simulate  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BASE = {"dr": 0.02, "depth": 0.2, "structure": "none", "dt": 0.001}
SCHEMES = [("paper's scheme (the default)", {}),
           ("stabilised options (corrected surface gradient, density relaxation 0.2)",
            {"free_surface_gradient": "corrected", "density_relaxation": 0.2})]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=10.0)
    ap.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "still_water_drift.png")
    args = ap.parse_args()
    set_threads(1)
    fig, axes = plt.subplots(len(SCHEMES), 1, figsize=(13, 2.6 * len(SCHEMES)))
    for ax, (label, options) in zip(axes, SCHEMES):
        rec, st, _ = simulate(scene_from_dict({**BASE, **options, "t_end": args.t_end,
                                               "snapshots": [0.0]}))
        f = st.kind == FLUID
        x0, z0 = rec.snapshots["x"][0][f], rec.snapshots["z"][0][f]
        dx, dz = st.x[f] - x0, st.z[f] - z0
        disp = np.hypot(dx, dz) / BASE["dr"]
        top = z0 > BASE["depth"] - BASE["dr"]
        flagged = int(st.free_surface[f][top].sum())
        ax.quiver(x0, z0, dx, dz, angles="xy", scale_units="xy", scale=1, width=0.0012)
        ax.set_aspect("equal")
        ax.set_xlim(-0.02, 2.02)
        ax.set_ylim(-0.01, 0.23)
        ax.set_ylabel("z [m]")
        ax.set_title(f"{label}: largest {disp.max():.1f} dr, mean {disp.mean():.2f} dr, "
                     f"top row still flagged {flagged} of {int(top.sum())}", fontsize=9)
        print(f"{label}: t = {args.t_end:g} s, largest {disp.max():.2f} dr, mean {disp.mean():.3f} "
              f"dr, top-row particles flagged as surface {flagged} of {int(top.sum())}")
    axes[-1].set_xlabel("x [m]")
    fig.suptitle(f"Displacement of each fluid particle from t = 0 to {args.t_end:g} s "
                 "(arrows to true scale), still water d = 0.2 m, dr = 0.02 m", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)


if __name__ == "__main__":
    main()
