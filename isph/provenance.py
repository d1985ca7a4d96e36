"""Which code made a result: package version, git commit and a digest of the code."""
from __future__ import annotations

import ast
import hashlib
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
                               capture_output=True, text=True, timeout=10,
                               check=True).stdout.strip()
        return head + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def attributes() -> dict:
    return {"isph_version": __version__, "git_commit": git_commit()}


def _without_docstrings(tree: ast.AST) -> ast.AST:
    """``tree`` with the docstring of the module and of every class and function removed."""
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if (body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                    and isinstance(body[0].value.value, str)):
                node.body = body[1:] or [ast.Pass()]
    return tree


def code_digest(folder=None, skip=()) -> str:
    """SHA-256 over the code of every ``*.py`` in ``folder`` (default: this package) but the
    names in ``skip``: each file's name and its syntax tree without docstrings, so that
    comments, docstrings and line wrapping do not change it and any change to what the code
    does does. (``ast.dump`` may differ between Python versions; the project pins 3.11.)"""
    folder = Path(folder) if folder is not None else Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(folder.glob("*.py")):
        if path.name in skip:
            continue
        tree = _without_docstrings(ast.parse(path.read_text(), filename=str(path)))
        digest.update(path.name.encode() + b"\0" + ast.dump(tree).encode() + b"\0")
    return digest.hexdigest()
