"""Shared fixtures of the test suite."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD_SCRIPT = ROOT / "tools" / "build_handouts.py"
BUILD_TIMEOUT = 900  # seconds; the project's target is the whole build in under 3 minutes


def run_jerie(*args, cwd=None, input=None):
    """Run ``python -m jerie ARGS`` and return the CompletedProcess (text)."""
    return subprocess.run([sys.executable, "-m", "jerie", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, input=input)


@pytest.fixture
def jerie_cli():
    return run_jerie


@pytest.fixture(scope="session")
def handout_build(tmp_path_factory):
    """The handout build, run once per test session into a temporary folder.

    Returns (output folder, build report or None, the build's command, exit status and
    output). tests/test_notebooks.py (each notebook executes) and tests/test_handouts.py
    (the PDFs) share it.
    """
    root = tmp_path_factory.getbasetemp() / "jerie-handout-build"
    root.mkdir(parents=True, exist_ok=True)
    log_file = root / "build-log.txt"
    cmd = [sys.executable, str(BUILD_SCRIPT), "--out", str(root), "--keep-going"]
    try:
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=BUILD_TIMEOUT)
        log = (f"$ {' '.join(cmd)}\nexit status {proc.returncode}\n"
               f"--- stdout\n{proc.stdout}\n--- stderr\n{proc.stderr}")
    except subprocess.TimeoutExpired as exc:
        log = f"$ {' '.join(cmd)}\nthe build took longer than {BUILD_TIMEOUT} s\n{exc}"
    log_file.write_text(log)
    report_file = root / "handouts" / "build-report.json"
    report = json.loads(report_file.read_text()) if report_file.exists() else None
    return root, report, log
