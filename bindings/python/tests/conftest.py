"""Shared fixtures for the isocast Python tests (run by ctest with PYTHONPATH=<build>/python)."""
import os
import pathlib
import struct
import zlib

import numpy as np
import pytest

import isocast

SOURCE_DIR = pathlib.Path(os.environ.get("ISOCAST_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[3]))


@pytest.fixture(scope="session")
def cli():
    """The built `isocast` binary: $ISOCAST_CLI (ctest sets it), else next to the package."""
    path = os.environ.get("ISOCAST_CLI")
    if not path:
        path = str(pathlib.Path(isocast.__file__).resolve().parents[2] / "bin" / "isocast")
    if not os.access(path, os.X_OK):
        pytest.skip(f"no isocast CLI at {path}")
    return path


@pytest.fixture(scope="session")
def sphere():
    return isocast.make_builtin("sphere", 40)


def read_png(path):
    """Decodes an 8-bit RGBA or RGB, non-interlaced PNG (what the C++ writer writes)."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    assert depth == 8 and interlace == 0 and color_type in (2, 6)
    channels = 4 if color_type == 6 else 3
    raw = zlib.decompress(idat)
    stride = width * channels
    out = np.zeros((height, stride), np.int32)
    prev = np.zeros(stride, np.int32)
    for y in range(height):
        line = raw[y * (stride + 1):(y + 1) * (stride + 1)]
        ftype, cur = line[0], np.frombuffer(line[1:], np.uint8).astype(np.int32)
        if ftype == 0:
            row = cur
        elif ftype == 2:
            row = (cur + prev) & 255
        else:  # Sub, Average, Paeth depend on the left neighbour: byte by byte
            row = np.zeros(stride, np.int32)
            for x in range(stride):
                a = row[x - channels] if x >= channels else 0
                b = prev[x]
                c = prev[x - channels] if x >= channels else 0
                if ftype == 1:
                    p = a
                elif ftype == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                row[x] = (cur[x] + p) & 255
        out[y] = row
        prev = row
    img = out.astype(np.uint8).reshape(height, width, channels)
    if channels == 3:
        img = np.concatenate([img, np.full((height, width, 1), 255, np.uint8)], axis=2)
    return img
