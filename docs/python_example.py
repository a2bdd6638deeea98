"""Renders an orbit of the MRI sample with isocast's Python module and saves it as a PNG strip.

    scripts/fetch_data.sh                      # data/mri/ch2.nii.gz (the MRIcron T1 template)
    PYTHONPATH=build/python python3 docs/python_example.py [out.png]

The volume comes from nibabel, as a scientist's script would have it, and reaches isocast
without a copy. Axis order: nibabel's array is indexed [i, j, k] = [x, y, z] and, for a NIfTI
file, stored in Fortran order (i fastest), which is isocast's own memory order, so
Volume.from_numpy wraps it as it is. (A C-order array, as SimpleITK's GetArrayFromImage gives,
is indexed [z, y, x] instead; that is wrapped as it is too.) The geometry comes from the affine:
NIfTI's world is RAS in mm, the same as isocast's, so the view names mean what they say.
"""
import sys
import time

import nibabel
import numpy as np

import isocast

path = "data/mri/ch2.nii.gz"
out = sys.argv[1] if len(sys.argv) > 1 else "ch2_orbit.png"

img = nibabel.load(path)
# dataobj keeps the stored dtype (uint8 here); get_fdata() would make a float64 copy.
voxels = np.asanyarray(img.dataobj)
affine = img.affine                          # voxel (i, j, k) -> RAS mm
spacing = np.linalg.norm(affine[:3, :3], axis=0)
orientation = affine[:3, :3] / spacing       # unit columns: the world direction of i, j, k
volume = isocast.Volume.from_numpy(voxels, spacing=spacing, origin=affine[:3, 3],
                                   orientation=orientation, name=path)
assert np.shares_memory(volume.to_numpy(), voxels)  # no copy
print(volume, "range", volume.range())

# The first suggested isovalue separates the head from the air: the skin, opaque. The second
# (the bright scalp fat and white matter of a T1 scan) shows through it where the skin is thin.
skin, inner = isocast.suggest_isovalues(volume, 2)
surfaces = [isocast.Surface(skin, (0.91, 0.76, 0.65, 0.6)),
            isocast.Surface(inner, (0.95, 0.93, 0.88, 1.0))]
settings = isocast.RenderSettings(surfaces=surfaces, method=isocast.Method.TwoPass, n=5)
renderer = isocast.make_cpu_renderer()

views = []
start = time.perf_counter()
for azimuth in range(0, 360, 45):  # 0 = anterior, 90 = the patient's left
    params = isocast.CameraParams(azimuth_deg=azimuth, elevation_deg=15, zoom=1.3,
                                  width=256, height=256)
    frame = renderer.render(volume, params, settings)
    views.append(frame.color)
    s = frame.stats
    print(f"azimuth {azimuth:3d}: {s['samples_per_pixel']:.1f} samples/pixel, "
          f"{s['time_ms']:.0f} ms")
print(f"8 views in {time.perf_counter() - start:.1f} s")

isocast.write_png(out, np.concatenate(views, axis=1))  # a 2048x256 strip
print("wrote", out)
