"""Real data: a NIfTI scan through nibabel and numpy renders as through the C++ reader."""
import numpy as np
import pytest

import isocast
from conftest import SOURCE_DIR

nibabel = pytest.importorskip("nibabel")
MRI = SOURCE_DIR / "data" / "mri" / "ch2.nii.gz"


@pytest.mark.skipif(not MRI.exists(), reason="no data/mri/ch2.nii.gz (scripts/fetch_data.sh)")
def test_nibabel_volume_matches_the_cpp_reader():
    img = nibabel.load(str(MRI))
    voxels = np.asanyarray(img.dataobj)
    spacing = np.linalg.norm(img.affine[:3, :3], axis=0)
    vol = isocast.Volume.from_numpy(voxels, spacing=spacing, origin=img.affine[:3, 3],
                                    orientation=img.affine[:3, :3] / spacing)
    assert np.shares_memory(vol.to_numpy(), voxels)  # nibabel's array is Fortran order
    ref = isocast.load(str(MRI))
    assert vol.dims == ref.dims and vol.dtype == ref.dtype
    np.testing.assert_allclose(vol.affine, ref.affine, atol=1e-5)
    np.testing.assert_array_equal(vol.to_numpy("C"), ref.to_numpy("C"))
    # Both views through the same code: renders agree to the pixel.
    kwargs = dict(iso=[isocast.suggest_isovalues(ref, 1)[0]], size=(96, 96), view="left",
                  method="twopass", n=4)
    a, b = isocast.render(vol, **kwargs), isocast.render(ref, **kwargs)
    assert a.stats["hit_pixels"] > 1000
    assert isocast.compare_frames(a, b, 1.0)["identical"]
