"""Builds the isocast Python package through the project's CMake build (see pyproject.toml).

build_ext configures CMakeLists.txt for the Python running pip (sys.executable), builds the
isocast_python target and installs it with `cmake --install --component python` into the
folder setuptools makes the wheel from. ISOCAST_PIP_BUILD_DIR (default build-pip) is setuptools'
build folder; the CMake build inside it is kept, so a second install rebuilds only what
changed. CMAKE_BUILD_PARALLEL_LEVEL sets the jobs (default 2).
"""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
BUILD_BASE = Path(os.environ.get("ISOCAST_PIP_BUILD_DIR") or ROOT / "build-pip").resolve()


def cmake_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*isocast\s+VERSION\s+([0-9][0-9.]*)", text)
    if not match:
        sys.exit(f"setup.py: {ROOT / 'CMakeLists.txt'}: no 'project(isocast VERSION X.Y.Z' "
                 "to take the version from")
    return match.group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        cmake = shutil.which("cmake")
        if cmake is None:
            sys.exit("setup.py: cmake is not on PATH (Debian: apt-get install cmake, or "
                     "scripts/install_deps.sh)")
        module = Path(self.get_ext_fullpath(ext.name)).resolve()
        build_dir = Path(self.build_temp).resolve() / "cmake"  # one per Python version
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or "2"
        # The install rule of bindings/python/CMakeLists.txt puts the module and __init__.py
        # into the package folder that setuptools makes the wheel from.
        steps = [
            [cmake, "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
             f"-DPython3_EXECUTABLE={sys.executable}", "-DISOCAST_BUILD_PYTHON=ON",
             "-DISOCAST_BUILD_TESTS=OFF", "-DISOCAST_BUILD_BENCHMARKS=OFF",
             "-DISOCAST_BUILD_FUZZERS=OFF", f"-DISOCAST_PYTHON_INSTALL_DIR={module.parent.parent}"],
            [cmake, "--build", build_dir, "--target", "isocast_python", "--parallel", jobs],
            [cmake, "--install", build_dir, "--component", "python"],
        ]
        for step in steps:
            print("setup.py:", " ".join(map(str, step)), flush=True)
            subprocess.run(step, check=True)
        if not module.exists():
            sys.exit(f"setup.py: the CMake build installed no {module.name} into {module.parent} "
                     f"(the Python it built for is not {sys.executable}?)")


BUILD_BASE.mkdir(parents=True, exist_ok=True)  # egg_info wants its folder to exist
setup(
    version=cmake_version(),
    packages=["isocast"],
    package_dir={"isocast": "bindings/python/isocast"},
    ext_modules=[Extension("isocast._isocast", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
    options={"build": {"build_base": str(BUILD_BASE)}, "egg_info": {"egg_base": str(BUILD_BASE)}},
    zip_safe=False,
)
