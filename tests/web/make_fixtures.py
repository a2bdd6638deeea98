#!/usr/bin/python3
"""Writes the browser tests' small volumes into a folder: the same field (two blobs and a rod,
anisotropic spacing, an oblique orientation) as NIfTI (.nii.gz, sform), NRRD (gzip, LPS space)
and MetaImage (.mha, raw), plus a corrupt .nii.gz and a file of an unknown format."""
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
    dirs = " ".join("(" + ",".join(repr(float(v)) for v in lps[:3, c]) + ")" for c in range(3))
    header = ("NRRD0004\ntype: int16\ndimension: 3\nspace: left-posterior-superior\n"
              f"sizes: {' '.join(map(str, data.shape))}\nspace directions: {dirs}\n"
              f"kinds: domain domain domain\nendian: little\nencoding: gzip\n"
              f"space origin: ({','.join(repr(float(v)) for v in lps[:3, 3])})\n\n")
    raw = data.astype("<i2").tobytes(order="F")
    (out / "blobs.nrrd").write_bytes(header.encode() + gzip.compress(raw))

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
