"""Cost of one time step: stage by stage, against particle spacing, thread count and PPE
solver. Prints a table of medians over repeated steps, and ratios measured in the same run.

    python benchmarks/step_cost.py [--steps 30]

The machine is shared and noisy: compare the ratios, not the absolute times across runs.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from isph import scene_from_dict
from isph._jit import set_threads
from isph.scenes import build_particles
from isph.simulation import constants_for
from isph.step import advance


def time_steps(dr, threads, solver, steps):
    set_threads(threads)
    sc = scene_from_dict({"dr": dr, "depth": 0.2, "wave": {"amplitude": 0.06}, "structure": "1:1",
                          "t_end": 1.0, "dt": 0.001, "ppe": {"solver": solver}})
    state, flume = build_particles(sc)
    c = constants_for(sc, state.mass)
    advance(state, c, 0.001, flume)  # compile and warm up
    times, iters = [], []
    for _ in range(steps):
        t0 = time.perf_counter()
        rep = advance(state, c, 0.001, flume)
        times.append(time.perf_counter() - t0)
        iters.append(rep.ppe_iterations)
    return state.n, statistics.median(times), statistics.median(iters)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=30)
    args = ap.parse_args()
    rows = []
    for dr in (0.02, 0.01, 0.005):
        for threads in (1, 2):
            for solver in ("bicgstab", "direct"):
                if dr == 0.005 and solver == "direct" and threads == 2:
                    continue
                n, t, it = time_steps(dr, threads, solver, args.steps)
                rows.append((dr, threads, solver, n, t, it))
    base = {(r[0], r[2]): r[4] for r in rows if r[1] == 1}
    print(f"{'dr [m]':>7} {'threads':>7} {'solver':>9} {'particles':>9} {'ms/step':>8} "
          f"{'PPE it.':>7} {'vs 1 thread':>11} {'us/particle':>11}")
    for dr, threads, solver, n, t, it in rows:
        print(f"{dr:7.3f} {threads:7d} {solver:>9} {n:9d} {1e3 * t:8.1f} {it:7.0f} "
              f"{base[(dr, solver)] / t:11.2f} {1e6 * t / n:11.2f}")


if __name__ == "__main__":
    main()
