"""Driver of a still-water experiment that was tried and not adopted (README, "Still water over
10 s"): the scheme with a hydrostatic reference split out of the pressure (modes 1, 2) or with
the last pressure in the prediction (mode 3, incremental projection). The modes live in a patch
to isph/, not in the package:

    git worktree add /tmp/split 39849d0 && cd /tmp/split
    git apply benchmarks/experiments/still_water_split.patch
    PYTHONPATH=. python benchmarks/experiments/still_water_split.py PHASE MODE [key=value ...]

PHASE: still2 | still10 (flat flume, d = 0.2 m, dr = 0.02 m, 2 or 10 s) | wave (a/d = 0.3,
1 s). MODE: 0 the paper's scheme; 1 P = P_h + p' with P_h = rho g (z_top - z), gravity out of
the prediction, L P_h into the PPE source and G(P_h) out of the correction (Eq. 16 inside,
difference form on the surface); 2 the same with the difference form inside; 3 incremental
(G(P^n) in the prediction, the PPE for P^(n+1) - P^n). key=value pairs are scene keys.
"""
import sys

import numpy as np

from isph import scene_from_dict, step, theory
from isph._jit import set_threads
from isph.operators import FLUID, WALL
from isph.simulation import simulate

BASE = {"dr": 0.02, "depth": 0.2, "structure": "none", "dt": 0.001}


def scene_keys(pairs):
    out = {}
    for pair in pairs:
        key, value = pair.split("=", 1)
        try:
            out[key] = float(value)
        except ValueError:
            out[key] = value
    return out


def still_water(options, t_end):
    rec, st, fl = simulate(scene_from_dict({**BASE, **options, "t_end": t_end,
                                            "snapshots": [0.0]}))
    f = st.kind == FLUID
    disp = np.hypot(st.x[f] - rec.snapshots["x"][0][f], st.z[f] - rec.snapshots["z"][0][f])
    bed = (st.kind == WALL) & (st.z < 0) & (st.x > 0.06) & (st.x < fl.x_toe - 0.06)
    volume = (st.mass / st.rho[f]).sum() / (st.mass / rec.snapshots["rho"][0][f]).sum() - 1
    return (f"max / mean displacement {disp.max() / BASE['dr']:.2f} / "
            f"{disp.mean() / BASE['dr']:.3f} dr, bed p {st.p[bed].mean() / (1000 * 9.81 * 0.2):.3f}"
            f" rho g d, volume {volume:+.2%}, {rec.status}")


def wave(options):
    rec, _, _ = simulate(scene_from_dict({**BASE, **options, "t_end": 1.0,
                                          "wave": {"amplitude": 0.06}}))
    t, h = np.asarray(rec.time), np.asarray(rec.crest_elevation)
    e = np.abs(h - 0.06) / 0.06
    late = t >= 0.1
    speed = np.polyfit(t[late], np.asarray(rec.crest_x)[late], 1)[0] / theory.celerity(0.06, 0.2)
    return f"crest error mean / max {e[1:].mean():.1%} / {e[1:].max():.1%}, speed {speed - 1:+.1%}"


def main():
    set_threads(1)
    phase, mode, options = sys.argv[1], int(sys.argv[2]), scene_keys(sys.argv[3:])
    step.HYDRO = mode
    step.HYDRO_LEVEL = BASE["depth"] - 0.5 * BASE["dr"]
    result = wave(options) if phase == "wave" else still_water(options, float(phase[5:]))
    print(phase, "mode", mode, options, result)


if __name__ == "__main__":
    main()
