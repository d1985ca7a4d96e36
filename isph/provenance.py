"""Which code made a result: package version and git commit."""
from __future__ import annotations

import subprocess
from pathlib import Path

from . import __version__

_ROOT = Path(__file__).resolve().parent.parent


def git_commit() -> str:
    """Commit of the checkout that holds this package ("+dirty" when isph/ has uncommitted
    changes), or "unknown" outside a git checkout."""
    try:
        head = subprocess.run(["git", "-C", str(_ROOT), "rev-parse", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(_ROOT), "status", "--porcelain", "--", "isph"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
        return head + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def attributes() -> dict:
    return {"isph_version": __version__, "git_commit": git_commit()}
