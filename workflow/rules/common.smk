# Tables of the study, file names, and the solver hash that makes results go stale when isph/
# changes.
import hashlib
from pathlib import Path

import yaml

from isph.study import convergence_scene, runup_scene, timestep_scene


def _solver_hash():
    digest = hashlib.sha256()
    for path in sorted((Path(workflow.basedir) / "isph").glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


SOLVER = _solver_hash()
DEFAULTS = config.get("scene_defaults") or {}
CONFIG_TEXT = yaml.safe_dump(config, sort_keys=False)
CASES = {f"{c['test']:02d}": c for c in config["runup"]["cases"]}
SPACINGS = {f"{dr:g}": dr for dr in config["convergence"]["spacings"]}
STEPS = {f"{dt:g}": dt for dt in config["timestep"]["steps"]}
FIGURES = ["fig1", "fig2", "fig4", "fig6"]


wildcard_constraints:
    test=r"\d+",
    dr=r"[0-9.e-]+",
    dt=r"[0-9.e-]+",
