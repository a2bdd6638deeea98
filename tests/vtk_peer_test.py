#!/usr/bin/python3
"""ctest driver for scripts/vtk_peer.py, the VTK peer of the benchmark suite.

  vtk_peer_test.py bad-args SCRIPT WORKDIR   exit 2 on bad arguments and raw files (no VTK needed)
  vtk_peer_test.py render SCRIPT WORKDIR     both modes on a synthetic sphere: image, timings and
                                             depth; exit 77 (skipped) when VTK, or a display for
                                             it, is not available (scripts/install_deps.sh
                                             installs both)
"""
import importlib
import json
import math
import os
import subprocess
import sys

import numpy as np

SKIPPED = 77
# A sphere of radius 9 mm in a 40x32x16 volume spaced 1x1x2 mm: a wrong axis order or spacing
# gives no sphere, a wrong camera the wrong disc.
DIMS, SPACING, RADIUS, ISOVALUE = (40, 32, 16), (1.0, 1.0, 2.0), 9.0, 127.5
CENTRE = [(n - 1) * s / 2 for n, s in zip(DIMS, SPACING)]
EYE_DISTANCE, VIEW_ANGLE, SIZE = 60.0, 30.0, 160


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def write_sphere(path):
    k, j, i = np.meshgrid(*(np.arange(n) for n in reversed(DIMS)), indexing="ij")
    r = np.sqrt((i * SPACING[0] - CENTRE[0]) ** 2 + (j * SPACING[1] - CENTRE[1]) ** 2 +
                (k * SPACING[2] - CENTRE[2]) ** 2)
    values = np.rint(ISOVALUE + 10 * (RADIUS - r))  # 10 per mm: the surface is at r = RADIUS
    np.clip(values, 0, 255).astype(np.uint8).tofile(path)  # x fastest


def peer_args(raw, workdir, mode, size=f"{SIZE}x{SIZE}"):
    eye = [CENTRE[0], CENTRE[1], CENTRE[2] + EYE_DISTANCE]
    fmt = lambda v: ",".join(str(x) for x in v)
    return ["--mode", mode, "--raw", raw, "--dims", fmt(DIMS), "--type", "uint8",
            "--spacing", fmt(SPACING), "--isovalue", str(ISOVALUE), "--eye", fmt(eye),
            "--focal", fmt(CENTRE), "--up", "0,1,0", "--view-angle", str(VIEW_ANGLE),
            "--size", size, "--frames", "3", "--warmup", "1",
            "--png", os.path.join(workdir, f"{mode}.png"),
            "--json", os.path.join(workdir, f"{mode}.json"),
            "--depth", os.path.join(workdir, f"{mode}.depth")]


def run_peer(script, args):
    return subprocess.run([sys.executable, script] + args, capture_output=True, text=True)


def expect_bad(script, args, needle):
    p = run_peer(script, args)
    check(p.returncode == 2, f"exit {p.returncode}, not 2, for {needle!r}: {p.stderr}")
    check(needle in p.stderr, f"stderr does not say {needle!r}: {p.stderr}")


def bad_args(script, workdir):
    raw = os.path.join(workdir, "sphere.raw")
    write_sphere(raw)
    good = peer_args(raw, workdir, "raycast")
    short = os.path.join(workdir, "short.raw")
    with open(raw, "rb") as src, open(short, "wb") as dst:
        dst.write(src.read()[:-1])
    expect_bad(script, peer_args(short, workdir, "raycast"),
               f"{os.path.getsize(short)} bytes, but 40x32x16 uint8 needs {os.path.getsize(raw)}")
    expect_bad(script, peer_args(os.path.join(workdir, "absent.raw"), workdir, "raycast"),
               "absent.raw")
    expect_bad(script, peer_args(raw, workdir, "raycast", size="160"), "expected WxH")
    expect_bad(script, [a for a in good if a not in ("--view-angle", str(VIEW_ANGLE))],
               "one of the arguments --view-angle --parallel-scale is required")
    expect_bad(script, good + ["--parallel-scale", "10"], "not allowed with argument")
    expect_bad(script, good[:1] + ["mesh"] + good[2:], "invalid choice: 'mesh'")
    expect_bad(script, [a.replace("40,32,16", "40,0,16") for a in good], "positive values")
    expect_bad(script, good + ["--iso-step=-1"], "--iso-step must be positive")
    return 0


def count_hit_pixels(png):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    check(reader.GetOutput().GetDimensions()[:2] == (SIZE, SIZE), f"{png} is not {SIZE}x{SIZE}")
    rgb = numpy_support.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())
    return int(np.count_nonzero(rgb.reshape(SIZE * SIZE, -1)[:, :3].any(axis=1)))


def render(script, workdir):
    try:
        importlib.import_module("vtkmodules.vtkIOImage")
    except ImportError as e:
        print(f"skipped: VTK cannot be imported by {sys.executable}: {e}")
        return SKIPPED
    raw = os.path.join(workdir, "sphere.raw")
    write_sphere(raw)
    # The sphere's disc on screen, from its angular radius.
    disc = math.tan(math.asin(RADIUS / EYE_DISTANCE)) / math.tan(math.radians(VIEW_ANGLE / 2))
    disc_pixels = math.pi * (disc * SIZE / 2) ** 2
    for mode in ("raycast", "contour"):
        p = run_peer(script, peer_args(raw, workdir, mode))
        result = json.load(open(os.path.join(workdir, f"{mode}.json")))
        if p.returncode == 3:
            print(f"skipped: {result['reason']}")
            return SKIPPED
        check(p.returncode == 0, f"{mode}: exit {p.returncode}: {p.stderr}")
        check(result["available"] is True and result["mode"] == mode, f"{mode}: {result}")
        check(result["vtk_version"].startswith("9."), f"{mode}: VTK {result['vtk_version']}")
        check(result["renderer"] not in ("", "unknown"), f"{mode}: renderer {result['renderer']}")
        frames = result["frame_ms"]
        check(len(frames) == 3 and all(t > 0 for t in frames), f"{mode}: frame_ms {frames}")
        check(result["min_ms"] == min(frames) and result["min_ms"] <= result["median_ms"],
              f"{mode}: min {result['min_ms']} median {result['median_ms']}")
        if mode == "contour":
            check(result["triangles"] > 100, f"contour: {result['triangles']} triangles")
            check(result["extract_ms"] > 0, f"contour: extract_ms {result['extract_ms']}")
        hits = count_hit_pixels(os.path.join(workdir, f"{mode}.png"))
        check(not result["blank"] and result["hit_pixels"] == hits,
              f"{mode}: blank {result['blank']}, {result['hit_pixels']} hit pixels, PNG {hits}")
        check(abs(hits - disc_pixels) < 0.05 * disc_pixels,
              f"{mode}: {hits} hit pixels, the sphere's disc is {disc_pixels:.0f}")
        check(len(result["new_iso_ms_all"]) == 4 and result["new_iso_ms"] > 0,
              f"{mode}: new_iso_ms {result['new_iso_ms_all']}")
        # Depth along the ray: hit where the PNG is, and at the centre pixel the sphere's front,
        # EYE_DISTANCE - RADIUS away. The mesh interpolates the crossing; the ray cast stops
        # at a sample 0.5 mm apart without refining it, and its depth image lies about 1 mm
        # behind (VTK 9.1 on llvmpipe).
        depth = np.fromfile(os.path.join(workdir, f"{mode}.depth"), dtype=np.float32)
        check(depth.size == SIZE * SIZE, f"{mode}: depth has {depth.size} values")
        check(result["depth_hit_pixels"] == hits == np.count_nonzero(~np.isnan(depth)),
              f"{mode}: depth hits {result['depth_hit_pixels']}, PNG {hits}")
        centre = float(depth.reshape(SIZE, SIZE)[SIZE // 2, SIZE // 2])
        tolerance = 1.5 if mode == "raycast" else 0.25
        check(abs(centre - (EYE_DISTANCE - RADIUS)) < tolerance,
              f"{mode}: centre depth {centre:.3f} mm, the sphere is {EYE_DISTANCE - RADIUS} away")
        print(f"{mode}: {hits} hit pixels (disc {disc_pixels:.0f}), centre depth {centre:.2f} mm, "
              f"median {result['median_ms']:.1f} ms, new isovalue {result['new_iso_ms']:.1f} ms "
              f"on {result['renderer']}")
    return 0


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("bad-args", "render"):
        print(__doc__, file=sys.stderr)
        return 2
    command, script, workdir = sys.argv[1:]
    os.makedirs(workdir, exist_ok=True)
    try:
        return bad_args(script, workdir) if command == "bad-args" else render(script, workdir)
    except Failure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
