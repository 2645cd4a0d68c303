"""Builds the trigrasp module with the project's CMake (the target trigrasp_python).

pip install --no-build-isolation ./python runs it offline. TRIGRASP_BUILD_DIR names a build
tree already configured with TRIGRASP_PYTHON=ON to build the module in (no reconfiguration);
otherwise a private tree under pip's build folder is configured for this interpreter.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
SOURCE = HERE.parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("TRIGRASP_BUILD_DIR")
        build_dir = Path(given) if given else Path(self.build_temp).resolve() / "cmake"
        if not given:
            subprocess.run(
                ["cmake", "-S", str(SOURCE), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                 f"-DPython3_EXECUTABLE={sys.executable}", "-DTRIGRASP_PYTHON=ON",
                 "-DTRIGRASP_BUILD_TESTS=OFF", "-DTRIGRASP_BUILD_BENCH=OFF"],
                check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "trigrasp_python", "-j", jobs], check=True)
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        built = sorted((build_dir / "python").glob("trigrasp.*.so")) or sorted((build_dir / "python").glob("trigrasp*.so"))
        if not built:
            raise RuntimeError(f"no trigrasp module in {build_dir / 'python'}")
        shutil.copyfile(built[0], target)
        shutil.copyfile(HERE / "trigrasp.pyi", target.parent / "trigrasp.pyi")


setup(ext_modules=[CMakeExtension("trigrasp")], cmdclass={"build_ext": CMakeBuild})
