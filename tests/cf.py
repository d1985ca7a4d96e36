"""Run the CF-1.11 compliance checker on a file and return its error and warning counts."""
import json
import os
import shutil
import subprocess
import sys


def cf_check(path, tmp_path):
    exe = (shutil.which("compliance-checker", path=os.path.dirname(sys.executable))
           or shutil.which("compliance-checker"))
    assert exe, "compliance-checker is not installed (pip install '.[test]')"
    report = tmp_path / "cf.json"
    subprocess.run([exe, "--test=cf:1.11", "-f", "json", "-o", str(report), str(path)],
                   capture_output=True, text=True, timeout=300)
    result = next(iter(json.loads(report.read_text()).values()))
    return result["high_count"], result["medium_count"]
