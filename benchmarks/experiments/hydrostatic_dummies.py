"""Hydrostatic dummies under the filtered scheme (tried, not kept; README, "The default scheme:
filtered"): the flat flume with +-0.1 dr noise for 10 s, the 1:1 slope for 10 s from 1 s, the
wave for 1 s and tests 5 and 21 from the lattice, one run each, one thread.

    git apply benchmarks/experiments/hydrostatic_dummies.patch   # adds scene key dummy_pressure
    python benchmarks/experiments/hydrostatic_dummies.py flat dummy_pressure=hydrostatic
    (tasks: flat, flatclean, slope, wave, test5, test21; key=value pairs are scene keys)
"""
import sys, numpy as np, yaml
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from isph import scene_from_dict, theory
from isph._jit import set_threads
from isph.operators import FLUID, WALL
from isph.simulation import simulate
from isph.study import convergence_scene, runup_scene
set_threads(1)
cfg = yaml.safe_load(open(__import__("pathlib").Path(__file__).resolve().parents[2] / "config.yaml"))
keys = dict(a.split("=") for a in sys.argv[2:])
keys = {k: (float(v) if v.replace('.', '').isdigit() else v) for k, v in keys.items()}
task = sys.argv[1]
D, DR = 0.2, 0.02
if task in ("flat", "slope", "flatclean"):
    raw = {"dr": DR, "depth": D, "dt": 0.001, "t_end": 10.0, "snapshots": [0.0, 1.0],
           "structure": "none" if task.startswith("flat") else "1:1", **keys}
    if task == "flat":
        raw["perturbation"] = {"amplitude": 0.1, "seed": 1}
    rec, st, fl = simulate(scene_from_dict(raw))
    f = st.kind == FLUID
    k = 0 if task.startswith("flat") else 1
    disp = np.hypot(st.x[f] - rec.snapshots["x"][k][f], st.z[f] - rec.snapshots["z"][k][f]) / DR
    rho0 = rec.snapshots["rho"][0][f]
    vol = (st.mass / st.rho[f]).sum() / (st.mass / rho0).sum() - 1
    bed = (st.kind == WALL) & (st.z < 0) & (st.x > 3 * DR) & (st.x < fl.x_toe - 3 * DR)
    print(task, keys, rec.status, f"max {disp.max():.2f} mean {disp.mean():.3f} dr, bed {st.p[bed].mean() / (1000 * 9.81 * D):.4f}, volume {vol:+.2%}")
elif task == "wave":
    raw = {**convergence_scene(0.02, cfg["convergence"], cfg.get("scene_defaults")), **keys}
    rec, _, _ = simulate(scene_from_dict(raw))
    t, h = np.asarray(rec.time), np.asarray(rec.crest_elevation)
    a, d = raw["wave"]["amplitude"], raw["depth"]
    e = np.abs(h[t > 0] - a) / a
    late = t >= 0.1
    speed = np.polyfit(t[late], np.asarray(rec.crest_x)[late], 1)[0] / theory.celerity(a, d)
    print(task, keys, rec.status, f"{np.nanmean(e):.1%} / {np.nanmax(e):.1%}, {speed - 1:+.1%}")
else:
    test = int(task[4:])
    case = next(c for c in cfg["runup"]["cases"] if c["test"] == test)
    raw = {**runup_scene(case, cfg["runup"], cfg.get("scene_defaults")), **keys}
    rec, _, _ = simulate(scene_from_dict(raw))
    print(task, keys, rec.status, f"R/d {np.nanmax(rec.runup) / case['d']:.3f}, particle {np.nanmax(rec.runup_particle) / case['d']:.3f}")
