"""ctest python.venv_install (not a pytest module): the package installs as a user installs it.

    venv_install.py SOURCE_DIR WORK_DIR VERSION [CMAKE_BUILD_DIR]

Makes a fresh venv (this Python, --system-site-packages for Debian's numpy) in WORK_DIR,
pip-installs SOURCE_DIR into it offline (--no-build-isolation --no-index), then, in isolated
mode (-I) from WORK_DIR, imports isocast from the venv's site-packages, checks its version is
VERSION (CMake's) and renders a numpy sphere on the CPU. With CMAKE_BUILD_DIR, setup.py builds
and installs the module from that build (ISOCAST_CMAKE_BUILD_DIR), so the library is not
compiled again; without it, it configures and builds its own in WORK_DIR/pip-build, kept
between runs.
"""
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

CHECK = r"""
import importlib.metadata, sys, sysconfig
from pathlib import Path
import numpy as np
import isocast

site = Path(sysconfig.get_paths()["platlib"]).resolve()
where = Path(isocast.__file__).resolve()
assert where.parent.parent == site, f"isocast imported from {where}, not from {site}"
versions = {isocast.__version__, importlib.metadata.version("isocast"), sys.argv[1]}
assert len(versions) == 1, f"module, wheel and CMake versions differ: {versions}"

z, y, x = np.mgrid[0:48, 0:48, 0:48].astype(np.float32)
distance = np.sqrt((x - 23.5) ** 2 + (y - 23.5) ** 2 + (z - 23.5) ** 2)  # [z, y, x]
vol = isocast.Volume.from_numpy(distance, spacing=(1.0, 1.0, 1.0))
frame = isocast.render(vol, iso=[16.0], size=(64, 64), view="anterior", backend="cpu")
hit = frame.layer >= 0
assert frame.stats["backend"] == "cpu", frame.stats["backend"]
assert hit[32, 32] and not hit[0, 0] and not hit[63, 63], "the sphere is not where it should be"
assert 0 < hit.sum() == frame.stats["hit_pixels"] < 64 * 64, hit.sum()
print(f"venv_install: isocast {isocast.__version__} from {where}: {hit.sum()} hit pixels")
"""


def run(what, step, log, **kwargs):
    """Runs one step with its output in the log; on failure shows the log's end and exits 1."""
    start = time.monotonic()
    with open(log, "a") as out:
        out.write(f"$ {' '.join(map(str, step))}\n")
        out.flush()
        rc = subprocess.run(step, stdout=out, stderr=subprocess.STDOUT, **kwargs).returncode
    if rc != 0:
        print(Path(log).read_text()[-6000:])
        sys.exit(f"venv_install: step failed ({rc}): {' '.join(map(str, step))}")
    print(f"venv_install: {what}: {time.monotonic() - start:.1f} s", flush=True)


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    source, work, version = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve(), sys.argv[3]
    work.mkdir(parents=True, exist_ok=True)
    log = work / "log.txt"
    log.write_text("")
    venv = work / "venv"
    python = venv / "bin" / "python"
    # The caller's Python and pip settings (PYTHONPATH, PIP_USER, an index) are not the test's.
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("PYTHON", "PIP_")) and k != "VIRTUAL_ENV"}
    env.update(ISOCAST_PIP_BUILD_DIR=str(work / "pip-build"), PIP_NO_INDEX="1", PIP_NO_CACHE_DIR="1",
               PIP_DISABLE_PIP_VERSION_CHECK="1", PYTHONDONTWRITEBYTECODE="1")
    if len(sys.argv) == 5:
        env["ISOCAST_CMAKE_BUILD_DIR"] = str(Path(sys.argv[4]).resolve())

    if venv.exists():
        shutil.rmtree(venv)  # a fresh venv each run: a real install, not one left from before
    run("venv", [sys.executable, "-m", "venv", "--system-site-packages", venv], log, env=env,
        cwd=work)
    run("pip install", [python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "-v",
                        source], log, env=env, cwd=work)
    # -I: no PYTHON* variables, no script or current folder on sys.path, so only the installed
    # package can be found (CHECK asserts where it came from).
    rc = subprocess.run([python, "-I", "-c", CHECK, version], cwd=work, env=env).returncode
    if rc != 0:
        sys.exit(f"venv_install: the installed package failed (see above); log in {log}")


if __name__ == "__main__":
    main()
