#!/usr/bin/python3
"""Writes the browser tests' small volumes into a folder: the same field (two blobs and a rod,
anisotropic spacing, an oblique orientation) as NIfTI (.nii.gz, sform), NRRD (gzip, LPS space)
and MetaImage (.mha, raw); the field as float32 NIfTI with a NaN and infinities among its voxels;
a 4-D series (3 time steps of a ball that grows) as NIfTI and NRRD, and the NIfTI uncompressed
with its last step cut short; plus a corrupt .nii.gz and a file of an unknown format."""
import gzip
import sys
from pathlib import Path

import nibabel as nib
import numpy as np


def field(shape):
    i, j, k = np.meshgrid(*(np.arange(n, dtype=np.float64) for n in shape), indexing="ij")
    c = [(n - 1) / 2 for n in shape]
    blob1 = np.exp(-((i - c[0] * 0.7) ** 2 + (j - c[1]) ** 2 + (k - c[2]) ** 2) / 40.0)
    blob2 = np.exp(-((i - c[0] * 1.3) ** 2 + (j - c[1] * 0.8) ** 2 + (k - c[2] * 1.2) ** 2) / 25.0)
    rod = np.exp(-((i - c[0]) ** 2 + (j - c[1] * 1.3) ** 2) / 3.0) * (abs(k - c[2]) < c[2] * 0.8)
    return (1000 * (blob1 + blob2 + 0.8 * rod)).astype(np.int16)


def growing_ball(shape, steps):
    """A Gaussian ball off the centre whose width grows with the step: i, j, k, t."""
    i, j, k = np.meshgrid(*(np.arange(n, dtype=np.float64) for n in shape), indexing="ij")
    r2 = (i - shape[0] * 0.45) ** 2 + (j - shape[1] * 0.55) ** 2 + (k - shape[2] * 0.5) ** 2
    return np.stack([1000 * np.exp(-r2 / (30.0 + 40.0 * t)) for t in range(steps)],
                    axis=-1).astype(np.int16)


def nrrd_header(shape, type_name, lps, steps=1):
    """An attached-header gzip NRRD's header for `shape` voxels in LPS space (`lps`: a 4x4
    voxel-to-world matrix), with a 4th time axis when `steps` > 1."""
    dirs = " ".join("(" + ",".join(repr(float(v)) for v in lps[:3, c]) + ")" for c in range(3))
    sizes = " ".join(map(str, shape)) + (f" {steps}" if steps > 1 else "")
    return (f"NRRD0004\ntype: {type_name}\ndimension: {4 if steps > 1 else 3}\n"
            f"space: left-posterior-superior\nsizes: {sizes}\n"
            f"space directions: {dirs}{' none' if steps > 1 else ''}\n"
            f"kinds: domain domain domain{' time' if steps > 1 else ''}\nendian: little\n"
            f"encoding: gzip\nspace origin: ({','.join(repr(float(v)) for v in lps[:3, 3])})\n\n")


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    data = field((40, 36, 30))  # i fastest on disk (Fortran order)
    spacing = (0.9, 1.1, 1.6)
    # RAS affine with a small rotation about z.
    a = np.radians(20)
    rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    affine = np.eye(4)
    affine[:3, :3] = rot @ np.diag(spacing)
    affine[:3, 3] = (-20.0, -15.5, 8.25)
    img = nib.Nifti1Image(data, affine)
    img.set_sform(affine, code=1)
    img.set_qform(affine, code=1)
    nib.save(img, out / "blobs.nii.gz")

    # NRRD in LPS: the same world, x and y negated.
    lps = affine.copy()
    lps[:2, :] *= -1
    raw = data.astype("<i2").tobytes(order="F")
    header = nrrd_header(data.shape, "int16", lps)
    (out / "blobs.nrrd").write_bytes(header.encode() + gzip.compress(raw))

    # float32 with values NIfTI readers turn into 0: NaN and -inf inside the blobs, +inf in the
    # background (where a reader that kept it would draw a spike).
    values = data.astype(np.float32)
    values[13, 18, 14] = np.nan
    values[26, 14, 18] = -np.inf
    values[8, 30, 22] = np.inf
    img = nib.Nifti1Image(values, affine)
    img.set_sform(affine, code=1)
    nib.save(img, out / "nonfinite.nii.gz")

    # The 4-D series: NIfTI (t the 4th axis, slowest on disk) and NRRD, the same steps.
    series = growing_ball((32, 28, 24), 3)
    img = nib.Nifti1Image(series, affine)
    img.set_sform(affine, code=1)
    nib.save(img, out / "ball4d.nii.gz")
    nib.save(img, out / "ball4d.nii")
    raw = series.astype("<i2").tobytes(order="F")
    header = nrrd_header(series.shape[:3], "int16", lps, series.shape[3])
    (out / "ball4d.nrrd").write_bytes(header.encode() + gzip.compress(raw))
    whole = (out / "ball4d.nii").read_bytes()
    (out / "ball4d.nii").unlink()
    (out / "short4d.nii").write_bytes(whole[: len(whole) - series[..., 0].nbytes // 2])

    # MetaImage: the same voxels, an axis-aligned RAS-less (LPS) frame.
    mha = ("ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
           f"DimSize = {' '.join(map(str, data.shape))}\n"
           f"ElementSpacing = {' '.join(map(str, spacing))}\nOffset = 10 -4 2.5\n"
           "ElementType = MET_SHORT\nElementDataFile = LOCAL\n")
    (out / "blobs.mha").write_bytes(mha.encode() + raw)

    good = (out / "blobs.nii.gz").read_bytes()
    (out / "corrupt.nii.gz").write_bytes(good[: len(good) // 3])
    (out / "notes.txt").write_bytes(b"not a volume\n")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
