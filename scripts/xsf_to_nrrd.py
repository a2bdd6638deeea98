#!/usr/bin/python3
"""Converts the first 3-D data grid of an XCrySDen XSF file (gzip or not) to a gzip NRRD
(float32), for the benchmark's "electron density" model. XSF grids are general: x fastest, the
origin and three spanning vectors (in Angstrom, written as mm) span the grid from its first to
its last point, so voxel spacing is |vector| / (count - 1) along each.

    scripts/xsf_to_nrrd.py IN.xsf[.gz] OUT.nrrd
"""
import array
import gzip
import sys


def read_grid(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        lines = iter(f.read().splitlines())
    for line in lines:
        if line.strip().startswith("BEGIN_DATAGRID_3D") or line.strip().startswith("DATAGRID_3D_"):
            if line.strip().startswith("BEGIN_DATAGRID_3D"):
                next(lines)  # the grid's name line
            break
    else:
        raise SystemExit(f"{path}: no DATAGRID_3D block")
    dims = [int(v) for v in next(lines).split()]
    origin = [float(v) for v in next(lines).split()]
    span = [[float(v) for v in next(lines).split()] for _ in range(3)]
    values = []
    count = dims[0] * dims[1] * dims[2]
    for line in lines:
        if line.strip().startswith("END_DATAGRID"):
            break
        values.extend(float(v) for v in line.split())
        if len(values) >= count:
            break
    if len(values) < count or len(dims) != 3:
        raise SystemExit(f"{path}: the grid holds {len(values)} values, expected {count}")
    data = array.array("f", values[:count])
    if sys.byteorder == "big":
        data.byteswap()
    return dims, origin, span, data


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    dims, origin, span, data = read_grid(sys.argv[1])
    directions = [[x / (dims[a] - 1) for x in span[a]] for a in range(3)]
    vec = lambda v: "(" + ",".join(f"{x:.9g}" for x in v) + ")"
    header = (
        "NRRD0004\n"
        "type: float\n"
        "dimension: 3\n"
        "space: right-anterior-superior\n"
        f"sizes: {dims[0]} {dims[1]} {dims[2]}\n"
        f"space directions: {' '.join(vec(d) for d in directions)}\n"
        f"space origin: {vec(origin)}\n"
        "endian: little\n"
        "encoding: gzip\n\n"
    )
    with open(sys.argv[2], "wb") as f:
        f.write(header.encode())
        f.write(gzip.compress(data.tobytes()))


if __name__ == "__main__":
    main()
