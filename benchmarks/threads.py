"""Threads that help one big run and never hurt two small ones.

1. One big run (the propagation case at dr = 0.005 m, 0.2 s) on 1 and on 2 Numba threads:
   the speed-up of the second thread.
2. The small run of the speed issue (the propagation case at dr = 0.02 m, 0.3 s) with the
   default settings, alone and two started at once: how much longer each takes side by side.
3. The big run with default settings, alone and two side by side.

Each figure is the wall time of a whole `python -m isph run` process (compile or cache load
included, as a user sees it), the median of ``--repeats`` rounds, in one sitting.

    python benchmarks/threads.py [--repeats 3] [--out benchmarks/threads.txt]
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def scene_file(folder, dr, t_end):
    from isph.study import convergence_scene

    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    sc = convergence_scene(dr, cfg["convergence"], cfg.get("scene_defaults"))
    sc["t_end"] = t_end
    path = Path(folder) / f"prop_{dr:g}_{t_end:g}.yaml"
    path.write_text(yaml.safe_dump(sc))
    return path


def launch(scene, out, threads=None):
    cmd = [sys.executable, "-m", "isph", "run", str(scene), "-o", str(out), "--quiet"]
    if threads:
        cmd += ["--threads", str(threads)]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def timed(scene, folder, threads=None, pair=False):
    """Wall time [s] of one run, or of each of two started together (their mean)."""
    t0 = time.perf_counter()
    procs = [launch(scene, Path(folder) / f"o{k}.nc", threads) for k in range(2 if pair else 1)]
    ends = []
    for p in procs:
        p.wait()
        ends.append(time.perf_counter() - t0)
        if p.returncode != 0:
            raise RuntimeError(f"run failed: {scene}")
    return statistics.mean(ends)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "threads.txt"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        big = scene_file(folder, 0.005, 0.2)
        small = scene_file(folder, 0.02, 0.3)
        timed(small, folder)  # compile once, so that every timed run loads the cache
        rows = []
        for label, scene, kw in [("big, 1 thread", big, {"threads": 1}),
                                 ("big, 2 threads", big, {"threads": 2}),
                                 ("small, default, alone", small, {}),
                                 ("small, default, two side by side", small, {"pair": True}),
                                 ("big, default, alone", big, {}),
                                 ("big, default, two side by side", big, {"pair": True})]:
            times = [timed(scene, folder, **kw) for _ in range(args.repeats)]
            rows.append((label, statistics.median(times), min(times), max(times)))
            print(f"{label:34s} median {rows[-1][1]:7.2f} s  (min {rows[-1][2]:.2f}, max "
                  f"{rows[-1][3]:.2f})", flush=True)
    t = {r[0]: r[1] for r in rows}
    lines = ["| run | wall, median [s] | min | max |", "| --- | --- | --- | --- |"]
    lines += [f"| {r[0]} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f} |" for r in rows]
    lines += ["",
              f"second thread on the big run: {t['big, 1 thread'] / t['big, 2 threads']:.2f} "
              "times the speed of one",
              f"small runs side by side: each takes {t['small, default, two side by side'] / t['small, default, alone']:.2f} "
              "times as long as alone",
              f"big runs side by side: each takes {t['big, default, two side by side'] / t['big, default, alone']:.2f} "
              "times as long as alone"]
    print("\n".join(lines[-3:]))
    Path(args.out).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
