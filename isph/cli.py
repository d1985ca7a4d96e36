"""Command line: ``python -m isph run SCENE.yaml -o OUT.nc`` and ``python -m isph keys``.

Exit status: 0 when the run completed, 1 when it diverged (its file is still written, with
``status = diverged``), 2 when the scene was refused before any computation.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .parameters import SceneError, keys_table, load_scene


def _run(args) -> int:
    try:
        scene = load_scene(args.scene)
    except (SceneError, OSError) as err:
        print(f"isph: {args.scene}: {err}", file=sys.stderr)
        return 2
    from .io import write_netcdf
    from .simulation import Progress, run_scene

    progress = None if args.quiet else Progress(scene.t_end, label=f"[{Path(args.scene).stem}] ")
    try:
        ds = run_scene(scene, threads=args.threads, progress=progress or False)
    except SceneError as err:
        print(f"isph: {args.scene}: {err}", file=sys.stderr)
        return 2
    write_netcdf(ds, args.output)
    status = ds.attrs["status"]
    summary = (f"isph: {status}: {ds.attrs['n_steps']} steps, {ds.attrs['n_particles']} particles, "
               f"{ds.attrs['wall_time_s']:.1f} s wall time -> {args.output}")
    if "runup" in ds:
        summary += f"; max run-up {ds.attrs['max_runup']:.4f} m"
    print(summary, file=sys.stderr)
    if status != "completed":
        print(f"isph: run diverged: {ds.attrs['status_reason']}", file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m isph", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a scene file and write its netCDF results")
    run.add_argument("scene", help="scene file (YAML); `python -m isph keys` lists its keys")
    run.add_argument("-o", "--output", required=True, help="netCDF file to write")
    run.add_argument("--threads", type=int, default=None, help="Numba threads (default: all)")
    run.add_argument("--quiet", action="store_true", help="no progress lines")
    sub.add_parser("keys", help="print the scene keys with units, ranges and defaults")
    args = parser.parse_args(argv)
    if args.command == "keys":
        print(keys_table())
        return 0
    return _run(args)


if __name__ == "__main__":
    sys.exit(main())
