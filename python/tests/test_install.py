"""pip install --no-build-isolation works offline: into a virtual environment that sees the
system's numpy, building the module in the build tree ctest runs in (TRIGRASP_BUILD_DIR, so
nothing is compiled twice; docs/python.md gives the from-scratch command)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import OBJECTS, SANITIZED, SOURCE


@pytest.mark.skipif("TRIGRASP_BUILD_DIR" not in os.environ, reason="needs the build tree (run by ctest)")
@pytest.mark.skipif(SANITIZED, reason="a sanitized module is not installed")
def test_pip_install_into_a_venv_offline(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1", PIP_NO_CACHE_DIR="1")
    # The system's pip, run by the venv's interpreter, installs into the venv.
    subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index", "-q",
                    str(SOURCE / "python")], check=True, env=env, cwd=tmp_path)
    code = ("import trigrasp, sys; o = trigrasp.Object.from_csv(sys.argv[1]); "
            "print(trigrasp.__file__); print(trigrasp.plan(o, 0.3).grasps[0].min_region)")
    proc = subprocess.run([str(python), "-c", code, str(OBJECTS / "ellipse40.csv")], capture_output=True, text=True,
                          env=env, cwd=tmp_path, check=True)
    where, shortest = proc.stdout.split()
    assert Path(where).resolve().is_relative_to(venv.resolve())
    assert int(shortest) > 0
    assert (Path(where).parent / "trigrasp.pyi").is_file()
