"""Volumes from numpy: dtypes, layouts, zero copy, geometry, and bad input."""
import gc
import warnings

import numpy as np
import pytest

import isocast

DTYPES = [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32, np.float32, np.float64]


def ramp(shape, dtype, order="C"):
    a = (np.arange(np.prod(shape)) % 100).reshape(shape).astype(dtype)
    return np.asarray(a, order=order)


@pytest.mark.parametrize("dtype", DTYPES)
def test_round_trip_c_order(dtype):
    a = ramp((4, 5, 6), dtype)  # [z, y, x]
    vol = isocast.Volume.from_numpy(a)
    assert vol.dims == (6, 5, 4)
    assert vol.dtype == np.dtype(dtype)
    back = vol.to_numpy()
    assert back.shape == a.shape and back.dtype == a.dtype
    np.testing.assert_array_equal(back, a)
    # value(i, j, k) is (x, y, z): the last numpy axis is x.
    assert vol.value(5, 1, 2) == a[2, 1, 5]
    assert vol.range() == (float(a.min()), float(a.max()))


@pytest.mark.parametrize("dtype", DTYPES)
def test_round_trip_fortran_order(dtype):
    a = ramp((6, 5, 4), dtype, order="F")  # [x, y, z]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no CopyWarning: wrapped as it is
        vol = isocast.Volume.from_numpy(a)
    assert vol.dims == (6, 5, 4)
    assert vol.value(5, 1, 2) == a[5, 1, 2]
    back = vol.to_numpy()
    assert back.flags.f_contiguous and back.shape == (6, 5, 4)
    assert np.shares_memory(back, a)
    np.testing.assert_array_equal(back, a)
    np.testing.assert_array_equal(vol.to_numpy("C"), a.T)


def test_zero_copy_and_mutation_visible():
    a = np.zeros((8, 9, 10), np.float32)
    vol = isocast.Volume.from_numpy(a)
    view = vol.to_numpy()
    assert np.shares_memory(view, a)
    a[3, 4, 5] = 7.5
    assert view[3, 4, 5] == 7.5
    assert vol.value(5, 4, 3) == 7.5
    view[0, 0, 0] = -2  # and the other way
    assert a[0, 0, 0] == -2


def test_volume_keeps_array_alive():
    vol = isocast.Volume.from_numpy(np.full((3, 4, 5), 9, np.int16))
    gc.collect()  # the only reference to the array is the Volume's
    assert vol.to_numpy().sum() == 9 * 60
    view = vol.to_numpy()
    del vol
    gc.collect()
    assert view.sum() == 9 * 60  # the view keeps the memory too


def test_read_only_array_gives_read_only_view():
    a = np.ones((2, 3, 4), np.uint8)
    a.setflags(write=False)
    vol = isocast.Volume.from_numpy(a)
    assert np.shares_memory(vol.to_numpy(), a)
    assert not vol.to_numpy().flags.writeable


def test_strided_input_is_copied_with_a_warning():
    big = ramp((8, 10, 12), np.int16)
    a = big[::2, :, ::3]
    with pytest.warns(isocast.CopyWarning, match="neither C nor Fortran"):
        vol = isocast.Volume.from_numpy(a)
    assert vol.dims == (4, 10, 4)
    assert not np.shares_memory(vol.to_numpy(), big)
    np.testing.assert_array_equal(vol.to_numpy(), a)
    # Strides closest to Fortran order: copied as [x, y, z].
    f = np.asfortranarray(big)[::2, ::2, ::2]
    with pytest.warns(isocast.CopyWarning, match=r"\[x, y, z\]"):
        vf = isocast.Volume.from_numpy(f)
    assert vf.dims == f.shape
    np.testing.assert_array_equal(vf.to_numpy(), f)


def test_non_native_byte_order_is_copied_with_a_warning():
    a = ramp((3, 4, 5), np.dtype(">u2") if np.little_endian else np.dtype("<u2"))
    with pytest.warns(isocast.CopyWarning, match="byte order"):
        vol = isocast.Volume.from_numpy(a)
    assert vol.dtype == np.dtype(np.uint16)
    np.testing.assert_array_equal(vol.to_numpy(), a)


def test_list_input_is_converted():
    vol = isocast.Volume.from_numpy([[[1.0, 2.0], [3.0, 4.0]]])
    assert vol.dims == (2, 2, 1)


def test_geometry():
    a = np.zeros((4, 5, 6), np.uint8)
    theta = np.deg2rad(30)
    rot = np.array([[np.cos(theta), -np.sin(theta), 0], [np.sin(theta), np.cos(theta), 0],
                    [0, 0, 1]])
    vol = isocast.Volume.from_numpy(a, spacing=(0.5, 0.75, 2), origin=(-10, 20, 5),
                                    orientation=rot, name="scan")
    assert vol.spacing == (0.5, 0.75, 2)
    assert vol.origin == (-10, 20, 5)
    np.testing.assert_allclose(vol.direction, rot)
    assert vol.source == "scan"
    aff = vol.affine
    np.testing.assert_allclose(aff[:3, :3], rot * [0.5, 0.75, 2])
    np.testing.assert_allclose(aff[:3, 3], [-10, 20, 5])
    lo, hi = vol.world_bounds()
    assert len(lo) == 3 and len(hi) == 3
    vol.spacing = (1, 1, 1)
    assert vol.spacing == (1, 1, 1)
    with pytest.raises(isocast.InputError, match="spacing"):
        vol.spacing = (1, 0, 1)


def test_nrrd_round_trip(tmp_path):
    a = ramp((5, 6, 7), np.int16)
    vol = isocast.Volume.from_numpy(a, spacing=(0.5, 1, 2), origin=(1, 2, 3))
    path = str(tmp_path / "v.nrrd")
    isocast.write_nrrd(vol, path)
    back = isocast.load(path)
    assert back.dims == vol.dims and back.dtype == vol.dtype
    np.testing.assert_array_equal(back.to_numpy(), a)
    np.testing.assert_allclose(back.spacing, vol.spacing)
    np.testing.assert_allclose(back.origin, vol.origin)
    np.testing.assert_allclose(back.direction, np.eye(3), atol=1e-12)


def test_raw_load(tmp_path):
    a = ramp((3, 4, 5), np.uint16)
    path = tmp_path / "v.raw"
    path.write_bytes(a.tobytes())
    vol = isocast.load(str(path), raw_dims=(5, 4, 3), raw_dtype="uint16", raw_spacing=(1, 2, 3))
    np.testing.assert_array_equal(vol.to_numpy(), a)
    assert vol.spacing == (1, 2, 3)


def test_builtins():
    names = isocast.builtin_names()
    assert "sphere" in names and "torus" in names
    b = isocast.make_builtin("sphere", 32)
    assert b.volume.dims == (32, 32, 32) and b.volume.dtype == np.float32
    assert b.sphere_radius > 0 and len(b.surfaces) >= 1
    assert b.volume.to_numpy().shape == (32, 32, 32)
    with pytest.raises(isocast.InputError, match="torus"):  # the message lists the known names
        isocast.make_builtin("no-such-volume")


@pytest.mark.parametrize("dtype", [np.bool_, np.int64, np.uint64, np.float16, np.complex64])
def test_bad_dtype(dtype):
    with pytest.raises(isocast.InputError, match="not supported"):
        isocast.Volume.from_numpy(np.zeros((2, 2, 2), dtype))


@pytest.mark.parametrize("shape", [(4, 4), (4,), (2, 2, 2, 2)])
def test_not_3d(shape):
    with pytest.raises(isocast.InputError, match="3-D" if len(shape) < 4 else "time series"):
        isocast.Volume.from_numpy(np.zeros(shape, np.float32))


def test_empty_axis_and_bad_geometry():
    with pytest.raises(isocast.InputError, match="dimension"):
        isocast.Volume.from_numpy(np.zeros((0, 2, 2), np.float32))
    a = np.zeros((2, 2, 2), np.float32)
    with pytest.raises(isocast.InputError, match="spacing"):
        isocast.Volume.from_numpy(a, spacing=(1, -1, 1))
    with pytest.raises(isocast.InputError, match="length"):
        isocast.Volume.from_numpy(a, orientation=np.diag([2.0, 1, 1]))
    with pytest.raises(isocast.InputError, match="singular"):
        isocast.Volume.from_numpy(a, orientation=[[1, 1, 0], [0, 0, 0], [0, 0, 1]])
    assert issubclass(isocast.InputError, ValueError)


def test_missing_and_corrupt_files(tmp_path):
    missing = str(tmp_path / "nope.nrrd")
    with pytest.raises(isocast.InputError, match="nope.nrrd"):
        isocast.load(missing)
    bad = tmp_path / "bad.nrrd"
    bad.write_bytes(b"NRRD0004\ntype: float\ndimension: 3\nsizes: 1000 1000 1000\n\n\0\0")
    with pytest.raises(isocast.InputError, match="bad.nrrd"):
        isocast.load(str(bad))
    with pytest.raises(isocast.InputError):
        isocast.load(str(tmp_path / "v.xyz"))
