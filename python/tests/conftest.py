"""Shared fixtures of the Python suite: the repository, the CLI the numbers are compared
with, and the MPEG-7 folder beside the checkout (tests that need it skip without it)."""

import os
import subprocess
from pathlib import Path

import pytest

import trigrasp  # noqa: F401  (fails early, naming PYTHONPATH, when the module is not built)

SOURCE = Path(__file__).resolve().parents[2]
OBJECTS = SOURCE / "scenarios" / "objects"
MPEG7 = SOURCE.parent / "shared" / "datasets" / "mpeg7"
# Set by ctest (python/CMakeLists.txt); build/ of the checkout otherwise.
CLI = Path(os.environ.get("TRIGRASP_CLI", SOURCE / "build" / "cli" / "trigrasp"))
SANITIZED = os.environ.get("TRIGRASP_SANITIZED") == "1"
# Child interpreters (examples, Ctrl-C tests) import the module this suite imported, from any folder.
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(Path(trigrasp.__file__).resolve().parent)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])


def run_cli(*args, check=True, cwd=None):
    """Runs the trigrasp CLI; returns the CompletedProcess (stdout, stderr as bytes)."""
    # A sanitized CLI has its runtime linked in; the preloaded one is the interpreter's.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    proc = subprocess.run([str(CLI), *map(str, args)], capture_output=True, cwd=cwd, env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"trigrasp {' '.join(map(str, args))}: exit {proc.returncode}: {proc.stderr.decode()}")
    return proc


def cli_message(*args):
    """The message of a CLI run that must fail with bad input: its one stderr line without 'trigrasp: '."""
    proc = run_cli(*args, check=False)
    assert proc.returncode == 2, (args, proc.returncode, proc.stderr)
    line = proc.stderr.decode().strip()
    assert line.startswith("trigrasp: "), line
    return line[len("trigrasp: "):]


@pytest.fixture
def ellipse():
    return trigrasp.Object.from_csv(str(OBJECTS / "ellipse40.csv"))


def strip_timings(json_text):
    """The plan JSON without its timings_us line (the one part that differs between runs)."""
    return "\n".join(line for line in json_text.splitlines() if not line.startswith('  "timings_us"'))
