"""Renders through the module: arrays, stats, parity with the CLI, errors, threads."""
import gc
import json
import subprocess
import threading
import time

import numpy as np
import pytest

import isocast
from conftest import read_png

TIME_KEYS = {"time_ms", "time_pass1_ms", "time_pass2_ms", "time_growth_ms", "skip_build_ms",
             "upload_ms", "prefetch_ms", "analysis_ms", "analysis_wait_ms"}


def without_times(stats):
    return {k: v for k, v in stats.items() if k not in TIME_KEYS}


def assert_same_frame(a, b):
    np.testing.assert_array_equal(a.color, b.color)
    np.testing.assert_array_equal(a.depth, b.depth)
    np.testing.assert_array_equal(a.layer, b.layer)
    np.testing.assert_array_equal(a.pixel_class, b.pixel_class)
    assert without_times(a.stats) == without_times(b.stats)


def gl_backends():
    ok, _ = isocast.gl_available()
    return ["cpu", "gl"] if ok else ["cpu"]


def test_frame_arrays(sphere):
    r = isocast.make_cpu_renderer()
    params = isocast.CameraParams(width=64, height=48, azimuth_deg=30)
    settings = isocast.RenderSettings(surfaces=sphere.surfaces, method=isocast.Method.TwoPass, n=4)
    f = r.render(sphere.volume, params, settings)
    assert (f.width, f.height) == (64, 48)
    assert f.color.shape == (48, 64, 4) and f.color.dtype == np.uint8
    assert f.depth.shape == (48, 64) and f.depth.dtype == np.float32
    assert f.layer.dtype == np.int8 and f.pixel_class.dtype == np.uint8
    hit = f.layer >= 0
    assert hit.sum() == f.stats["hit_pixels"] > 0
    assert np.all(np.isfinite(f.depth[hit])) and np.all(np.isinf(f.depth[~hit]))
    # The analytic answer: the first hit lies on the sphere |x - c| = r, within a step.
    cam = isocast.make_orbit_camera(sphere.volume, params)
    ys, xs = np.nonzero(hit)
    c, radius = np.array(sphere.sphere_center), sphere.sphere_radius
    for y, x in list(zip(ys, xs))[::25]:
        o, d = cam.ray(float(x), float(y))
        p = np.array(o) + f.depth[y, x] * np.array(d)
        assert abs(np.linalg.norm(p - c) - radius) < f.stats["step"]
    assert f.aux_depth.ndim == 2 and f.aux_layer.shape == f.aux_depth.shape
    assert f.aux_depth.shape[0] * 4 >= 48 and f.aux_depth.shape[1] * 4 >= 64  # 1/n resolution
    assert isocast.render(sphere, size=(16, 16), method="baseline").aux_depth is None
    assert f.class_image().shape == (48, 64, 4) and f.aux_image().ndim == 3
    assert_same_frame(r.render(sphere.volume, cam, settings), f)  # a Camera works as well
    assert set(f.stats["classes"]) == set(isocast.pixel_class_names())


def test_frame_views_keep_the_frame_alive(sphere):
    color = isocast.render(sphere, size=(32, 32)).color  # the Frame itself is gone
    gc.collect()
    assert color.shape == (32, 32, 4) and color[..., 3].min() == 255
    assert not color.flags.owndata


def test_stats_match_the_cli_keys(sphere, cli, tmp_path):
    stats_path = tmp_path / "s.json"
    subprocess.run([cli, "render", "--volume", "builtin:sphere", "--builtin-size", "40",
                    "--size", "32x32", "--backend", "cpu", "--out", str(tmp_path / "c.png"),
                    "--stats", str(stats_path)], check=True, capture_output=True)
    cli_stats = json.loads(stats_path.read_text())
    stats = isocast.render(sphere, size=(32, 32), backend="cpu").stats  # both the defaults
    assert list(stats) == list(cli_stats)


def cli_render(cli, tmp_path, volume_args, view_args):
    out, depth, stats = tmp_path / "c.png", tmp_path / "d.pfm", tmp_path / "s.json"
    subprocess.run([cli, "render", *volume_args, *view_args, "--backend", "cpu",
                    "--out", str(out), "--depth", str(depth), "--stats", str(stats)],
                   check=True, capture_output=True)
    return read_png(out), isocast.read_depth(str(depth)), json.loads(stats.read_text())


def test_parity_with_cli_builtin(cli, tmp_path, sphere):
    view = ["--size", "72x56", "--view", "left", "--azimuth", "20", "--elevation", "15",
            "--method", "twopass", "--n", "4"]
    color, depth, stats = cli_render(cli, tmp_path, ["--volume", "builtin:sphere",
                                                     "--builtin-size", "40"], view)
    f = isocast.render(sphere, size=(72, 56), view="left", azimuth=20, elevation=15,
                       method="twopass", n=4, backend="cpu")
    np.testing.assert_array_equal(f.color, color)
    np.testing.assert_array_equal(f.depth, depth)
    assert without_times(f.stats) == without_times(stats)


def test_parity_with_cli_numpy_volume(cli, tmp_path):
    # An anisotropic, rotated, Fortran-order int16 volume rendered from numpy directly and by
    # the CLI from the NRRD the C++ writer made of it.
    x, y, z = np.meshgrid(np.arange(30), np.arange(24), np.arange(18), indexing="ij")
    field = 1000 - 40 * np.sqrt((x - 14) ** 2 + ((y - 11) * 1.3) ** 2 + ((z - 9) * 1.8) ** 2)
    field[x > 22] -= 300
    a = np.asfortranarray(field.astype(np.int16))
    t = np.deg2rad(25)
    rot = [[np.cos(t), 0, np.sin(t)], [0, 1, 0], [-np.sin(t), 0, np.cos(t)]]
    vol = isocast.Volume.from_numpy(a, spacing=(0.8, 1.0, 1.5), origin=(5, -3, 2),
                                    orientation=rot)
    assert np.shares_memory(vol.to_numpy(), a)
    path = tmp_path / "v.nrrd"
    isocast.write_nrrd(vol, str(path))
    view = ["--iso=600:ff8040", "--iso=200:4080ff:0.4", "--size", "64x64", "--azimuth", "35",
            "--elevation", "-20", "--method", "baseline"]
    color, depth, stats = cli_render(cli, tmp_path, ["--volume", str(path)], view)
    f = isocast.render(vol, iso=[(600, (1.0, 0x80 / 255, 0x40 / 255)),
                                 (200, (0x40 / 255, 0x80 / 255, 1.0, 0.4))],
                       size=(64, 64), azimuth=35, elevation=-20, method="baseline",
                       backend="cpu")
    assert f.stats["hit_pixels"] > 100
    np.testing.assert_array_equal(f.color, color)
    np.testing.assert_array_equal(f.depth, depth)
    cli_stats = without_times(stats)
    assert cli_stats.pop("volume") == str(path)
    mine = without_times(f.stats)
    assert mine.pop("volume") == "numpy array"
    assert mine == cli_stats


def test_compare_frames(sphere):
    base = isocast.render(sphere, size=(48, 48), method="baseline")
    two = isocast.render(sphere, size=(48, 48), method="twopass", n=4)
    f = isocast.compare_frames(base, base)
    assert f["identical"] and f["psnr_db"] == float("inf") and f["pixels"] == 48 * 48
    f = isocast.compare_frames(two, base)
    assert f["hit_miss_mismatch"] == 0 and f["layer_mismatch"] == 0
    assert isocast.difference_image(two, base).shape == (48, 48, 4)
    with pytest.raises(isocast.InputError, match="size"):
        isocast.compare_frames(two, isocast.render(sphere, size=(16, 16)))


def test_png_and_depth_writers(sphere, tmp_path):
    f = isocast.render(sphere, size=(40, 30))
    png = tmp_path / "f.png"
    isocast.write_png(str(png), f.color)
    np.testing.assert_array_equal(read_png(png), f.color)
    isocast.write_png(str(png), np.ascontiguousarray(f.color[..., :3]))
    np.testing.assert_array_equal(read_png(png), f.color)
    for ext in ("pfm", "nrrd"):
        path = str(tmp_path / f"d.{ext}")
        isocast.write_depth(path, f.depth)
        np.testing.assert_array_equal(isocast.read_depth(path), f.depth)
    with pytest.raises(isocast.InputError, match="uint8"):
        isocast.write_png(str(png), f.depth)


def test_camera_params_and_presets():
    p = isocast.CameraParams()
    p.apply(isocast.ViewPreset.Left)
    assert (p.azimuth_deg, p.elevation_deg) == (90, 0)
    p.apply("superior")
    assert p.elevation_deg == 90
    with pytest.raises(isocast.InputError, match="view"):
        p.apply("sideways")


def test_bad_render_input(sphere):
    r = isocast.make_cpu_renderer()
    params = isocast.CameraParams(width=16, height=16)
    with pytest.raises(isocast.InputError, match="surface"):
        r.render(sphere.volume, params, isocast.RenderSettings())
    good = isocast.RenderSettings(surfaces=[isocast.Surface(0.0)])
    for name, value in [("n", 0), ("step", -1.0)]:
        s = isocast.RenderSettings(surfaces=[isocast.Surface(0.0)],
                                   method=isocast.Method.TwoPass)
        setattr(s, name, value)
        with pytest.raises(isocast.InputError):
            r.render(sphere.volume, params, s)
    with pytest.raises(isocast.InputError, match="16384"):
        r.render(sphere.volume, isocast.CameraParams(width=0, height=16), good)
    with pytest.raises(isocast.InputError, match="method"):
        isocast.render(sphere, method="fast")
    with pytest.raises(isocast.InputError, match="backend"):
        isocast.render(sphere, backend="vulkan")
    with pytest.raises(isocast.InputError, match="iso"):
        isocast.render(sphere, iso=["a", "b", "c"])


def test_no_isosurface_names_the_python_argument(sphere):
    # The library says "use --iso VALUE" to the CLI; Python's messages name iso= instead.
    messages = []
    with pytest.raises(isocast.InputError, match=r"iso=VALUE") as e:
        isocast.render(sphere.volume, iso=[], size=(16, 16))
    messages.append(str(e.value))
    constant = isocast.Volume.from_numpy(np.full((8, 8, 8), 7, np.uint8))
    with pytest.raises(isocast.InputError, match=r"single value.*iso=VALUE") as e:
        isocast.render(constant, size=(16, 16))
    messages.append(str(e.value))
    params = isocast.CameraParams(width=16, height=16)
    with pytest.raises(isocast.InputError, match=r"settings\.surfaces is empty") as e:
        isocast.make_cpu_renderer().render(sphere.volume, params, isocast.RenderSettings())
    messages.append(str(e.value))
    adaptive = isocast.AdaptiveRenderer(isocast.make_cpu_renderer())
    with pytest.raises(isocast.InputError, match=r"settings\.surfaces is empty") as e:
        adaptive.settle(sphere.volume, params, isocast.RenderSettings(), 2)
    messages.append(str(e.value))
    assert not [m for m in messages if "--iso" in m], messages


def test_stats_say_why_the_backend_was_chosen(sphere):
    params = isocast.CameraParams(width=16, height=16)
    settings = isocast.RenderSettings(surfaces=sphere.surfaces)
    for name in ["cpu", "auto"] + gl_backends()[1:]:
        r = isocast.make_backend(name)
        stats = r.render(sphere.volume, params, settings).stats
        assert stats["backend_reason"] == r.reason != ""
    assert isocast.make_cpu_renderer().reason == "asked for the cpu backend"
    ok, info = isocast.gl_available()
    if ok and "llvmpipe" in info:  # here and in CI: auto leaves the software rasterizer to "gl"
        auto = isocast.make_backend("auto")
        assert auto.render(sphere.volume, params, settings).stats["backend"] == "cpu"
        assert "llvmpipe" in auto.reason and "software rasterizer" in auto.reason


@pytest.mark.parametrize("backend", gl_backends())
def test_render_from_another_thread_while_one_runs(backend):
    vol = isocast.make_builtin("torus", 96).volume
    r = isocast.make_backend(backend, threads=1)
    surfaces = [isocast.Surface(0.0, (0.9, 0.7, 0.5))]
    big = isocast.CameraParams(width=512, height=512, elevation_deg=60)
    small = isocast.CameraParams(width=128, height=96, azimuth_deg=45)
    s_big = isocast.RenderSettings(surfaces=surfaces, method=isocast.Method.Baseline)
    s_small = isocast.RenderSettings(surfaces=surfaces, method=isocast.Method.TwoPass, n=4)
    serial_big = r.render(vol, big, s_big)
    serial_small = r.render(vol, small, s_small)

    started, result = threading.Event(), {}

    def worker():
        started.set()
        result["frame"] = r.render(vol, big, s_big)
        result["end"] = time.perf_counter()

    t = threading.Thread(target=worker)
    t.start()
    started.wait()
    main_start = time.perf_counter()  # runs only if the worker's render let the GIL go
    frame_small = r.render(vol, small, s_small)
    t.join()
    assert_same_frame(result["frame"], serial_big)
    assert_same_frame(frame_small, serial_small)
    if backend == "cpu":
        # The big render takes a good fraction of a second; this thread ran Python meanwhile.
        assert result["end"] - main_start > 0.02, "the GIL was held while rendering"


def test_concurrent_convenience_renders(sphere):
    frames = [None] * 4

    def work(i):
        frames[i] = isocast.render(sphere, size=(48, 40), azimuth=10 * (i % 2), threads=1, n=4)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert_same_frame(frames[0], frames[2])
    assert_same_frame(frames[1], frames[3])


@pytest.mark.skipif(not isocast.gl_available()[0], reason="no OpenGL 4.5 context here")
def test_gl_backend_against_cpu(sphere):
    gl = isocast.render(sphere, size=(64, 64), backend="gl")
    cpu = isocast.render(sphere, size=(64, 64), backend="cpu")
    assert gl.stats["backend"] == "gl"
    f = isocast.compare_frames(gl, cpu)
    assert f["hit_miss_share"] < 0.01 and f["layer_mismatch"] == 0


def test_adaptive_n_records_the_analysis_and_settles(sphere):
    frame = isocast.render(sphere, size=(96, 96), method="twopass", n="auto", backend="cpu")
    stats = frame.stats
    assert stats["method"] == "twopass"
    assert {"lone", "tooth", "S"} <= set(stats["aux"])
    assert stats["next_n"] == stats["n"], "settled within auto_frames"
    # The controller object itself, and T's analysis from numpy.
    adaptive = isocast.AdaptiveRenderer(isocast.make_cpu_renderer())
    assert adaptive.n == isocast.ControllerParams().n_start
    t = np.full((5, 5), -1, dtype=np.int8)
    t[0, 0] = 0           # lone
    t[2, 2] = t[2, 3] = 0  # two tooth texels
    a = isocast.analyze_aux(t)
    assert (a["lone"], a["tooth"], a["hits"]) == (1, 2, 3)


def test_the_defaults_are_certified_two_pass_with_the_adaptive_n_and_exact():
    ribs = isocast.make_builtin("ribs", 64)
    frame = isocast.render(ribs, size=(96, 96))
    s = frame.stats
    # n auto settles on certified two-pass or, where cheaper, the skipping baseline: both exact
    assert (s["intersect"], s["skip"]) == ("exact", "minmax")
    assert s["method"] in ("twopass", "baseline") and s["certify"] == (s["method"] == "twopass")
    assert isocast.DEFAULT_ADAPTIVE_N and "auto_history" in s
    plain = isocast.render(ribs, size=(96, 96), method="baseline", skip="none")
    assert isocast.compare_frames(frame, plain)["wrong_pixels"] == 0
    assert (frame.color == plain.color).all() and (frame.depth == plain.depth).all()
    two = isocast.render(ribs, size=(96, 96), method="twopass", n=5)
    assert (two.color == plain.color).all() and (two.depth == plain.depth).all()
    settings = isocast.RenderSettings()
    assert settings.method == isocast.Method.TwoPass and settings.certify
    assert settings.intersect == "exact"


def test_sampled_against_the_exact_surface():
    filaments = isocast.make_builtin("filaments", 64)
    frame = isocast.render(filaments, size=(96, 96), intersect="sampled", step=1.0,
                           method="baseline", compare_exact=True)
    vs = frame.stats["fidelity"]["vs_exact"]
    assert frame.stats["intersect"] == "sampled" and vs["wrong_pixels"] > 0
    exact = isocast.render(filaments, size=(96, 96), method="twopass", n=4, compare_exact=True)
    assert exact.stats["fidelity"]["vs_exact"]["wrong_pixels"] == 0
    with pytest.raises(isocast.InputError, match="intersect"):
        isocast.render(filaments, intersect="closest")


def test_growth_finds_what_the_papers_pass_two_loses():
    filaments = isocast.make_builtin("filaments", 96)
    base = isocast.render(filaments, size=(160, 160), method="baseline", intersect="sampled",
                          backend="cpu")
    grown = isocast.render(filaments, size=(160, 160), n=8, certify=False, intersect="sampled",
                           backend="cpu")
    plain = isocast.render(filaments, size=(160, 160), n=8, certify=False, growth=False,
                           intersect="sampled", backend="cpu")
    assert grown.stats["grown_hits"] > 0 and plain.stats["growth_rounds"] == 0
    assert (isocast.compare_frames(grown, base)["hit_miss_mismatch"]
            < isocast.compare_frames(plain, base)["hit_miss_mismatch"])


def test_view_files_round_trip_and_name_the_file(tmp_path):
    v = isocast.View()
    v.volume = "builtin:torus"
    v.camera = isocast.CameraParams(zoom=1.5, width=64, height=48)
    v.surfaces = [isocast.Surface(0.5, (1.0, 0.5, 0.25, 1.0))]
    v.method, v.n, v.growth = isocast.Method.TwoPass, 0, False
    path = str(tmp_path / "view.json")
    isocast.write_view(path, v)
    back = isocast.read_view(path)
    assert back.to_json() == v.to_json()
    assert (back.n, back.growth, back.camera.width) == (0, False, 64)
    assert isocast.view_from_json(v.to_json()).volume == "builtin:torus"
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "isocast-view", "version": 1, "n": 99}')
    with pytest.raises(isocast.InputError, match="bad.json: n"):
        isocast.read_view(str(bad))


@pytest.mark.skipif(not isocast.gl_available()[0], reason="no OpenGL 4.5 context here")
def test_gl_bricks_render_the_same(sphere):
    bricked = isocast.make_gl_renderer(max_brick_size=20)
    whole = isocast.make_gl_renderer()
    a = isocast.render(sphere, size=(64, 64), backend=bricked, n=4)
    b = isocast.render(sphere, size=(64, 64), backend=whole, n=4)
    assert a.stats["bricks"] > 1 and b.stats["bricks"] == 1
    for image in ("color", "depth", "layer", "pixel_class"):
        np.testing.assert_array_equal(getattr(a, image), getattr(b, image))
    with pytest.raises(isocast.InputError, match="max_brick_size"):
        isocast.make_gl_renderer(max_brick_size=1)


def test_skipping_draws_the_same_frame_with_fewer_samples(sphere):
    frames = {skip: isocast.render(sphere, size=(48, 40), method="twopass", n=3, skip=skip)
              for skip in ("none", "minmax")}
    np.testing.assert_array_equal(frames["none"].color, frames["minmax"].color)
    np.testing.assert_array_equal(frames["none"].depth, frames["minmax"].depth)
    assert frames["minmax"].stats["skip"] == "minmax" and frames["none"].stats["skip"] == "none"
    assert frames["minmax"].stats["voxel_reads"] * 2 < frames["none"].stats["voxel_reads"]
    s = isocast.RenderSettings(skip="none", skip_cells=[2, 8])
    assert s.skip == "none" and s.skip_cells == [2, 8]
    assert isocast.RenderSettings().skip == "minmax"
    with pytest.raises(isocast.InputError, match="skip"):
        isocast.RenderSettings(skip="fast")


def test_modified_makes_the_pyramid_again(sphere):
    a = np.zeros((20, 20, 20), np.float32)
    vol = isocast.Volume.from_numpy(a)
    surfaces = [isocast.Surface(0.5, (1, 1, 1))]
    first = isocast.render(vol, iso=surfaces, size=(24, 24), backend="cpu", method="baseline")
    assert first.stats["hit_pixels"] == 0
    a[8:12, 8:12, 8:12] = 1.0  # in place, through the view the Volume wraps
    vol.modified()
    second = isocast.render(vol, iso=surfaces, size=(24, 24), backend="cpu", method="baseline")
    assert second.stats["hit_pixels"] > 0
    assert second.stats["skip_build_ms"] > 0  # the pyramid was built again
