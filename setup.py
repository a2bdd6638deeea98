"""Builds the isocast Python package through the project's CMake build (see pyproject.toml).

build_ext configures CMakeLists.txt for the Python running pip (sys.executable), builds the
isocast_python target and installs it with `cmake --install --component python` into the
folder setuptools makes the wheel from. ISOCAST_PIP_BUILD_DIR (default build-pip) is setuptools'
build folder; the CMake build inside it is kept, so a second install rebuilds only what
changed. CMAKE_BUILD_PARALLEL_LEVEL sets the jobs (default 2). ISOCAST_CMAKE_BUILD_DIR names an
existing CMake build of this source (configured with the Python module, for this Python's
version) to build and install the module from instead, so that the library is not compiled a
second time (the venv test does this with the main build).
"""
import importlib.util
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path


def require_build_packages():
    """Stops with the README's way when this Python lacks what the build needs: a pyenv or
    conda Python has none of Debian's setuptools, wheel, numpy or pybind11, and pip would
    otherwise fail later and obscurely ("invalid command 'bdist_wheel'")."""
    needed = {"setuptools": "python3-setuptools", "wheel": "python3-wheel",
              "numpy": "python3-numpy", "pybind11": "pybind11-dev"}
    missing = [name for name in needed if importlib.util.find_spec(name) is None]
    # pybind11's CMake package is what the build uses; Debian's pybind11-dev installs it
    # without a Python module.
    if "pybind11" in missing and any(Path(p, "pybind11Config.cmake").exists() for p in
                                     ("/usr/lib/cmake/pybind11", "/usr/share/cmake/pybind11")):
        missing.remove("pybind11")
    if missing:
        sys.exit(f"setup.py: this Python ({sys.executable}) lacks {', '.join(missing)}, which "
                 "building isocast's module needs. Build it offline with Debian's packages, as the "
                 "README says: apt-get install " + " ".join(needed[m] for m in missing) +
                 ", then /usr/bin/python3 -m venv --system-site-packages v && "
                 "v/bin/pip install --no-build-isolation .")


require_build_packages()

from setuptools import Extension, setup  # noqa: E402 (after the check above)
from setuptools.command.build_ext import build_ext  # noqa: E402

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
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or "2"
        existing = os.environ.get("ISOCAST_CMAKE_BUILD_DIR")
        if existing:
            build_dir = Path(existing).resolve()
            if not (build_dir / "CMakeCache.txt").exists():
                sys.exit(f"setup.py: ISOCAST_CMAKE_BUILD_DIR={existing} is not a CMake build "
                         "(no CMakeCache.txt there)")
            steps = []
        else:
            build_dir = Path(self.build_temp).resolve() / "cmake"  # one per Python version
            steps = [[cmake, "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                      f"-DPython3_EXECUTABLE={sys.executable}", "-DISOCAST_BUILD_PYTHON=ON",
                      "-DISOCAST_BUILD_TESTS=OFF", "-DISOCAST_BUILD_BENCHMARKS=OFF",
                      "-DISOCAST_BUILD_FUZZERS=OFF", "-DISOCAST_PYTHON_INSTALL_DIR="]]
        # The python component's install rule (bindings/python/CMakeLists.txt) puts the module
        # and __init__.py into PREFIX/isocast, the package folder setuptools makes the wheel from.
        steps += [
            [cmake, "--build", build_dir, "--target", "isocast_python", "--parallel", jobs],
            [cmake, "--install", build_dir, "--component", "python", "--prefix",
             module.parent.parent],
        ]
        for step in steps:
            print("setup.py:", " ".join(map(str, step)), flush=True)
            subprocess.run(step, check=True)
        if not module.exists():
            sys.exit(f"setup.py: the CMake build in {build_dir} installed no {module.name} into "
                     f"{module.parent} (the Python it built for is not {sys.executable}'s "
                     "version, or it sets ISOCAST_PYTHON_INSTALL_DIR?)")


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
