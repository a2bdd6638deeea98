"""Time series from Python: 4-D arrays [t, z, y, x], load(time=) and load_series of 4-D files,
the built-in series; a NaN isovalue refused; and pip's message on a Python without the build's
packages."""
import math
import subprocess
import sys

import numpy as np
import pytest

import isocast
from conftest import SOURCE_DIR


def growing_spheres(steps=4, size=24):
    """A [t, z, y, x] float32 array: a sphere whose radius grows with t."""
    z, y, x = np.mgrid[0:size, 0:size, 0:size].astype(np.float32)
    d = np.sqrt((x - 11.5) ** 2 + (y - 11.5) ** 2 + (z - 11.5) ** 2)
    return np.stack([4.0 + 2 * t - d for t in range(steps)]).astype(np.float32)


def test_a_4d_array_renders_the_step_asked_for():
    a = growing_spheres()
    hits = []
    for t in range(a.shape[0]):
        frame = isocast.render(a, iso=[0.0], size=(48, 48), time=t, backend="cpu")
        alone = isocast.render(isocast.Volume.from_numpy(a[t]), iso=[0.0], size=(48, 48),
                               backend="cpu")
        assert np.array_equal(frame.color, alone.color), t
        hits.append(frame.stats["hit_pixels"])
    assert hits == sorted(hits) and hits[0] < hits[-1], hits
    with pytest.raises(isocast.InputError, match="has 4 steps, 0..3"):
        isocast.render(a, iso=[0.0], time=4)
    with pytest.raises(isocast.InputError, match="a 4-D array .* is a time series"):
        isocast.Volume.from_numpy(a)
    with pytest.raises(isocast.InputError, match="time= applies to"):
        isocast.render(isocast.Volume.from_numpy(a[0]), iso=[0.0], time=1)


def test_load_and_load_series_of_a_4d_file(tmp_path):
    a = growing_spheres(steps=3, size=10)
    # A NRRD with its time axis last (x fastest: the C-order [t, z, y, x] bytes as they are).
    path = tmp_path / "t.nrrd"
    header = ("NRRD0005\ntype: float\ndimension: 4\nsizes: 10 10 10 3\n"
              "kinds: domain domain domain time\nendian: little\nencoding: raw\n\n")
    path.write_bytes(header.encode() + a.astype("<f4").tobytes())
    for t in range(3):
        v = isocast.load(str(path), time=t)
        assert np.array_equal(v.to_numpy(), a[t]), t
    series = isocast.load_series(str(path))
    assert len(series) == series.steps == 3 and series.dims == (10, 10, 10)
    assert series.step_source(2) == f"{path} step 2"
    assert np.array_equal(series[-1].to_numpy(), a[2])
    frame = isocast.render(series, iso=[0.0], size=(32, 32), time=1, backend="cpu")
    assert frame.stats["hit_pixels"] > 0
    with pytest.raises(isocast.InputError, match="has no time step 3: it holds 3 steps"):
        isocast.load(str(path), time=3)


def test_builtin_series_grows():
    series = isocast.builtin_series("balloon", 24, 3)
    assert series.steps == 3
    hits = [isocast.render(series, size=(32, 32), time=t, iso=[0.0], backend="cpu")
            .stats["hit_pixels"] for t in range(3)]
    assert hits[0] < hits[1] < hits[2], hits


def test_nan_isovalue_is_refused():
    with pytest.raises(isocast.InputError, match="isovalue nan is not a finite number"):
        isocast.render(isocast.make_builtin("sphere", 16), iso=[math.nan], size=(8, 8))


def test_pip_without_the_build_packages_names_them():
    # -S: no site-packages, so none of Debian's setuptools, wheel or numpy.
    run = subprocess.run([sys.executable, "-S", str(SOURCE_DIR / "setup.py"), "bdist_wheel"],
                         capture_output=True, text=True, cwd=SOURCE_DIR)
    assert run.returncode != 0
    assert "lacks setuptools, wheel, numpy" in run.stderr, run.stderr
    assert "--no-build-isolation" in run.stderr and "apt-get install" in run.stderr, run.stderr
