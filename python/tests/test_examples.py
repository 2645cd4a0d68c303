"""Each example of python/examples runs and writes what it says."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import MPEG7, OBJECTS

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(name, *args, cwd):
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@pytest.mark.skipif(not MPEG7.is_dir(), reason="no ../shared/datasets/mpeg7")
def test_plan_silhouette_draws_the_plan(tmp_path):
    out = run("plan_silhouette.py", MPEG7 / "apple-1.png", "--out", tmp_path / "apple.png", cwd=tmp_path)
    assert "apple-1" in out and "shortest region" in out
    assert (tmp_path / "apple.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_validate_two_engines_prints_held_rates(tmp_path):
    out = run("validate_two_engines.py", OBJECTS / "ellipse40.csv", "--trials", 8, cwd=tmp_path)
    lines = [line for line in out.splitlines() if "held" in line]
    assert len(lines) >= 2 and all("/8 = " in line for line in lines)


def test_experiment_error_sweep_plots_held_rate_against_error(tmp_path):
    out = run("experiment_error_sweep.py", OBJECTS / "ellipse40.csv", "--trials", 4, "--work", tmp_path / "w",
              "--out", tmp_path / "sweep.png", cwd=tmp_path)
    assert "regions" in out and "centres" in out and "32 trials in 8 cells" in out
    assert (tmp_path / "sweep.png").stat().st_size > 1000


@pytest.mark.skipif(not MPEG7.is_dir(), reason="no ../shared/datasets/mpeg7")
def test_the_readme_python_lines_run(tmp_path):
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    block = readme.split("## Python", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    # The README's paths are relative to the checkout.
    proc = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True,
                          cwd=Path(__file__).resolve().parents[2], env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    assert len(proc.stdout.splitlines()) >= 4
