#!/usr/bin/env python3
"""Converts an InVesalius 3 project (.inv3) to a gzip NRRD in RAS space (stdlib only, streaming).

Usage: inv3_to_nrrd.py INPUT.inv3 OUTPUT.nrrd

An .inv3 file is a tar.gz whose members sit under a random folder name. main.plist gives
matrix shape as (z, y, x), dtype and spacing as (x, y, z); the matrix file is raw voxels,
x fastest, in the byte order of the machine that saved it (little-endian: x86).

Orientation (decided for Debian's invesalius-examples Cranium.inv3, orientation 1 = AXIAL):
the project stores no patient position, so it was read off slices written as PNGs.
  * k (z index) runs inferior -> superior: axial slice k=10 cuts the teeth and ears,
    k=54 the brain in the middle of the vault, and the sagittal slice i=128 shows the
    vault closing at high k and the orbits, sinuses and face at low k.
  * j (y index) runs posterior -> anterior: in every axial slice the teeth, nose and
    face are at high j, the occiput and the curved head rest (the patient is supine,
    the rest is behind the head) at low j. DICOM rows run the other way (anterior ->
    posterior for a supine patient); InVesalius flips each slice's rows on import
    (read_dcm_slice_as_np2(f)[::-1] in its dcm2memmap), which matches what we see.
  * i (x index) runs right -> left. A head looks the same mirrored, so this can't be
    read off the images. It follows from the above: InVesalius sorts axial slices by
    ascending z position, and DICOM's column direction, row direction and slice normal
    form a right-handed frame (L, P, S for a supine head-first scan); flipping the rows
    alone gives i = L, j = A, k = S. Columns were left as in DICOM (patient's right on
    the image's left, the radiological convention).
So in RAS the index axes are i: -x, j: +y, k: +z. The original scanner origin is lost,
so the origin written centres the volume on the world origin.
"""
import gzip
import os
import plistlib
import sys
import tarfile

# InVesalius (numpy) dtype name -> NRRD type and bytes per voxel.
TYPES = {"int8": ("int8", 1), "uint8": ("uint8", 1), "int16": ("int16", 2),
         "uint16": ("uint16", 2), "int32": ("int32", 4), "uint32": ("uint32", 4),
         "float32": ("float", 4), "float64": ("double", 8)}
# Direction of index axes i, j, k in RAS (see the docstring for the evidence).
AXIS_SIGN = (-1.0, 1.0, 1.0)
CHUNK = 1 << 20


def member(tar, name):
    """The tar member whose base name is `name` (paths start with a random folder)."""
    for m in tar.getmembers():
        if m.isfile() and os.path.basename(m.name) == name:
            return m
    sys.exit(f"inv3_to_nrrd: no {name} inside {tar.name}")


def fmt(x):
    return f"{x:.10g}"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__.split("\n\n")[1])
    src, dst = sys.argv[1], sys.argv[2]
    with tarfile.open(src, "r:gz") as tar:
        main_plist = plistlib.load(tar.extractfile(member(tar, "main.plist")))
        matrix = main_plist["matrix"]
        nz, ny, nx = matrix["shape"]
        ntype, size = TYPES[matrix["dtype"]]
        spacing = [float(s) for s in main_plist["spacing"]]  # x, y, z
        if main_plist.get("orientation", 1) != 1:
            sys.exit("inv3_to_nrrd: only axial (orientation 1) projects are supported")
        data = member(tar, matrix.get("filename", "matrix.dat"))
        expected = nx * ny * nz * size
        if data.size != expected:
            sys.exit(f"inv3_to_nrrd: {data.name} has {data.size} bytes, expected {expected}")

        dirs = [[0.0] * 3 for _ in range(3)]
        for a in range(3):
            dirs[a][a] = AXIS_SIGN[a] * spacing[a]
        counts = (nx, ny, nz)
        origin = [-sum(dirs[a][c] * (counts[a] - 1) / 2 for a in range(3)) for c in range(3)]
        vec = lambda v: "(" + ",".join(fmt(x) for x in v) + ")"
        header = "\n".join([
            "NRRD0004",
            f"# converted from {os.path.basename(src)} by isocast scripts/inv3_to_nrrd.py",
            f"# modality: {main_plist.get('modality', '?')}; orientation: see inv3_to_nrrd.py",
            f"type: {ntype}",
            "dimension: 3",
            "space: right-anterior-superior",
            f"sizes: {nx} {ny} {nz}",
            "space directions: " + " ".join(vec(d) for d in dirs),
            "kinds: domain domain domain",
            "endian: little",
            "encoding: gzip",
            "space units: \"mm\" \"mm\" \"mm\"",
            "space origin: " + vec(origin),
        ]) + "\n\n"

        # Write beside the target and rename, so an interrupted run leaves no partial file.
        tmp = dst + ".part"
        with open(tmp, "wb") as out:
            out.write(header.encode("ascii"))
            with gzip.GzipFile(fileobj=out, mode="wb", compresslevel=6, mtime=0) as gz:
                f = tar.extractfile(data)
                while chunk := f.read(CHUNK):
                    gz.write(chunk)
        os.replace(tmp, dst)
    print(f"inv3_to_nrrd: {dst}: {nx}x{ny}x{nz} {ntype}, spacing {spacing}")


if __name__ == "__main__":
    main()
