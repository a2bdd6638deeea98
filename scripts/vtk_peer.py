#!/usr/bin/python3
"""VTK as a peer of isocast's benchmark suite: one raw volume, one camera, timed frames.

  --mode raycast  vtkGPUVolumeRayCastMapper in isosurface blend mode (VTK's direct isosurfaces).
  --mode contour  the polygon route: vtkFlyingEdges3D extracts a mesh, a polydata mapper draws it.

Coordinates are VTK's image frame: voxel (i, j, k) sits at (i*SX, j*SY, k*SZ), raw data x
fastest, little-endian. An isocast world point w is D^T (w - origin) there, D being the volume's
direction matrix; where D is a reflection (det D < 0: the CT head, whose i runs right to left)
this frame mirrors the world, and the image is isocast's mirrored left to right. The surfaces
are opaque, grey 230/255 (isocast's --iso=V:e6e6e6), lit by VTK's headlight with isocast's
Blinn-Phong weights (ambient 0.15, diffuse 0.75, specular 0.3, power 40); background black.

What is timed: each frame is renderWindow.Render() followed by WaitForCompletion() (glFinish),
after --warmup untimed frames (shader compilation, texture and mesh upload). Under Xvfb the
frame includes the swap (a copy into the virtual screen). frame_ms is a frame at a fixed
isovalue (contour: a mesh already on the GPU). new_iso_ms is a frame with a new isovalue, as
interaction costs: the isovalue(s) alternate between V + --iso-step and V from one frame to the
next. Raycast: the frame with the new value. Contour: flying edges again (extract_ms) and the
frame that uploads and draws the new mesh (upload_frame_ms); new_iso_ms is their sum.

Depth (--depth): the distance in mm from the camera to the surface along each pixel's ray
(perspective: from the eye; parallel: from the view plane), float32, row 0 at the top as in the
PNG, NaN where the ray misses. From the z-buffer (contour: the window's; raycast: the mapper's
depth image in render-to-image mode, one more frame after the timed ones), unprojected through
the camera's projection at each pixel's centre. Image-frame mm are world mm (D is orthonormal).

VTK's isosurface mode with several isovalues: each sample finds the bracket of the ascending
isovalues its value falls in; where the bracket changes from one sample to the next, one surface
is composited front to back, shaded at that sample (no refinement; a step across two isovalues
composites only one). The search needs the values ascending, so this script sorts them; all are
opaque, so the nearest surface crossed is what is seen, as in isocast with opaque surfaces.

Exit status: 0 rendered (an image of background only is still 0, with "blank": true in the JSON
and a line on stderr); 2 bad arguments or raw file; 3 VTK or a GL context is not available (the
JSON then says why). Without DISPLAY it runs itself again under xvfb-run. VTK comes from Debian
(python3-vtk9 and xvfb, which scripts/install_deps.sh installs).
"""
import argparse
import ctypes
import ctypes.util
import json
import os
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

DTYPES = {"uint8": "u1", "int8": "i1", "uint16": "<u2", "int16": "<i2", "float32": "<f4"}
SURFACE_GREY = 230 / 255
SHADING = {"ambient": 0.15, "diffuse": 0.75, "specular": 0.3, "specular_power": 40.0}


def triple(text, kind=float):
    try:
        values = [kind(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected three comma-separated numbers, got {text!r}")
    return values


def positive_triple(kind):
    def parse(text):
        values = triple(text, kind)
        if min(values) <= 0:
            raise argparse.ArgumentTypeError(f"expected positive values, got {text!r}")
        return values

    return parse


def image_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH, got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"image size must be within 1..16384, got {text!r}")
    return w, h


def count(minimum):
    def parse(text):
        value = int(text)
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {text}")
        return value

    return parse


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--mode", required=True, choices=["raycast", "contour"])
    p.add_argument("--raw", required=True, help="raw voxels, x fastest, little-endian")
    p.add_argument("--dims", required=True, type=positive_triple(int), help="X,Y,Z")
    p.add_argument("--type", required=True, choices=sorted(DTYPES))
    p.add_argument("--spacing", required=True, type=positive_triple(float), help="SX,SY,SZ")
    p.add_argument("--isovalue", required=True, type=float, action="append",
                   help="repeat for several surfaces")
    p.add_argument("--eye", required=True, type=triple, help="camera position X,Y,Z")
    p.add_argument("--focal", required=True, type=triple, help="focal point X,Y,Z")
    p.add_argument("--up", required=True, type=triple, help="view up X,Y,Z")
    lens = p.add_mutually_exclusive_group(required=True)
    lens.add_argument("--view-angle", type=float, help="vertical view angle, degrees")
    lens.add_argument("--parallel-scale", type=float, help="orthographic: half the view height")
    p.add_argument("--size", required=True, type=image_size, help="WxH")
    p.add_argument("--frames", required=True, type=count(1), help="timed frames")
    p.add_argument("--warmup", required=True, type=count(0), help="untimed frames before them")
    p.add_argument("--iso-step", type=float,
                   help="the new isovalue's offset (default: 0.1%% of the value range)")
    p.add_argument("--png", required=True)
    p.add_argument("--json", required=True)
    p.add_argument("--depth", help="also write the depth along each ray here (float32)")
    args = p.parse_args(argv)
    if args.view_angle is not None and not 0 < args.view_angle < 180:
        p.error(f"--view-angle must be within (0, 180), got {args.view_angle}")
    if args.parallel_scale is not None and args.parallel_scale <= 0:
        p.error(f"--parallel-scale must be positive, got {args.parallel_scale}")
    if np.allclose(args.eye, args.focal):
        p.error("--eye and --focal must differ")
    if args.iso_step is not None and not (np.isfinite(args.iso_step) and args.iso_step > 0):
        p.error(f"--iso-step must be positive, got {args.iso_step}")
    return args


def raw_size_ok(args):
    """Whether the raw file holds exactly the voxels the arguments name; a message if not.
    Checked before any re-run under xvfb-run, which then reads the voxels once."""
    expected = args.dims[0] * args.dims[1] * args.dims[2] * np.dtype(DTYPES[args.type]).itemsize
    try:
        actual = os.path.getsize(args.raw)
    except OSError as e:
        print(f"vtk_peer: {args.raw}: {e.strerror}", file=sys.stderr)
        return False
    if actual != expected:
        print(f"vtk_peer: {args.raw}: {actual} bytes, but {args.dims[0]}x{args.dims[1]}x"
              f"{args.dims[2]} {args.type} needs {expected}", file=sys.stderr)
        return False
    return True


def load_raw(args):
    """The voxels as a flat array in file order (x fastest)."""
    return np.fromfile(args.raw, dtype=np.dtype(DTYPES[args.type]))


def write_json(path, result):
    with open(path, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")


def unavailable(args, reason):
    write_json(args.json, {"available": False, "reason": reason, "mode": args.mode})
    print(f"vtk_peer: skipped: {reason}", file=sys.stderr)
    return 3


def rerun_under_xvfb(args):
    """No display: runs this script again inside a virtual X server."""
    xvfb_run = shutil.which("xvfb-run")
    if not xvfb_run:
        return unavailable(args, "DISPLAY is unset and xvfb-run is missing "
                                 "(apt-get install xvfb)")
    w, h = args.size
    # -noreset: by default the server resets when its last client leaves, and VTK, which opens
    # the display more than once, then aborts on a refused connection. -a looks for a free
    # display from -n on; runs started at once from the same number race for it.
    cmd = [xvfb_run, "-a", "-n", str(100 + os.getpid() % 5000), "-s",
           f"-screen 0 {w}x{h}x24 -noreset", sys.executable, os.path.abspath(__file__)]
    cmd += sys.argv[1:]
    rc = subprocess.call(cmd)
    if not os.path.exists(args.json):  # Xvfb did not start, or the display went away
        return unavailable(args, f"no result from the run under xvfb-run (exit {rc})")
    return rc


def display_opens():
    """Whether DISPLAY names an X server that answers (VTK aborts the process when not)."""
    libx11 = ctypes.util.find_library("X11")
    if not libx11:
        return False
    x11 = ctypes.CDLL(libx11)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    display = x11.XOpenDisplay(None)
    if display:
        x11.XCloseDisplay(display)
    return bool(display)


def gl_renderer_name(window):
    for line in window.ReportCapabilities().splitlines():
        if line.startswith("OpenGL renderer string:"):
            return line.split(":", 1)[1].strip()
    return "unknown"


def make_image_data(vtk, args, voxels):
    from vtkmodules.util import numpy_support

    image = vtk.vtkImageData()
    image.SetDimensions(*args.dims)
    image.SetSpacing(*args.spacing)
    image.SetOrigin(0, 0, 0)
    native = voxels.astype(voxels.dtype.newbyteorder("="), copy=False)
    scalars = numpy_support.numpy_to_vtk(native, deep=True)
    scalars.SetName("scalars")
    image.GetPointData().SetScalars(scalars)
    return image


def add_raycast_volume(vtk, renderer, image, args):
    low, high = image.GetScalarRange()
    color = vtk.vtkColorTransferFunction()
    color.AddRGBPoint(low, SURFACE_GREY, SURFACE_GREY, SURFACE_GREY)
    color.AddRGBPoint(high, SURFACE_GREY, SURFACE_GREY, SURFACE_GREY)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(low, 1.0)
    opacity.AddPoint(high, 1.0)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(SHADING["ambient"])
    prop.SetDiffuse(SHADING["diffuse"])
    prop.SetSpecular(SHADING["specular"])
    prop.SetSpecularPower(SHADING["specular_power"])
    for i, v in enumerate(sorted(args.isovalue)):  # the bracket search needs them ascending
        prop.GetIsoSurfaceValues().SetValue(i, v)

    mapper = vtk.vtkGPUVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.SetBlendModeToIsoSurface()
    # isocast's default step (half the smallest spacing), at every pixel, no interactive coarsening.
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(0.5 * min(args.spacing))
    mapper.SetImageSampleDistance(1.0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer.AddVolume(volume)
    return mapper, volume


def add_contour_mesh(vtk, renderer, image, args):
    surfaces = vtk.vtkFlyingEdges3D()
    surfaces.SetInputData(image)
    for i, v in enumerate(args.isovalue):
        surfaces.SetValue(i, v)
    surfaces.ComputeNormalsOn()
    surfaces.ComputeScalarsOff()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(surfaces.GetOutputPort())
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    prop.SetColor(SURFACE_GREY, SURFACE_GREY, SURFACE_GREY)
    prop.SetAmbient(SHADING["ambient"])
    prop.SetDiffuse(SHADING["diffuse"])
    prop.SetSpecular(SHADING["specular"])
    prop.SetSpecularPower(SHADING["specular_power"])
    renderer.AddActor(actor)
    return surfaces


def set_camera(renderer, args):
    camera = renderer.GetActiveCamera()
    camera.SetPosition(*args.eye)
    camera.SetFocalPoint(*args.focal)
    camera.SetViewUp(*args.up)
    if args.parallel_scale is not None:
        camera.ParallelProjectionOn()
        camera.SetParallelScale(args.parallel_scale)
    else:
        camera.SetViewAngle(args.view_angle)
    camera.OrthogonalizeViewUp()
    renderer.ResetCameraClippingRange()


def time_frames(window, frames, warmup):
    for _ in range(warmup):
        window.Render()
        window.WaitForCompletion()
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        times.append(1e3 * (time.perf_counter() - t0))
    return times


def iso_values(args, step, frame):
    """The isovalues of new-isovalue frame `frame`: V + step and V in turn, V on the last."""
    shift = step if frame % 2 == 0 else 0.0
    return [v + shift for v in args.isovalue]


def time_new_raycast(window, prop, args, step, frames):
    """A new isovalue every frame: the frame that draws it."""
    times = []
    for f in range(max(2, frames + frames % 2)):  # even: ends on V, the image's value
        for i, v in enumerate(sorted(iso_values(args, step, f))):
            prop.GetIsoSurfaceValues().SetValue(i, v)
        t0 = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        times.append(1e3 * (time.perf_counter() - t0))
    return times


def time_new_contour(window, surfaces, args, step, frames):
    """A new isovalue every frame: flying edges on it, then the frame that uploads its mesh."""
    extract, upload = [], []
    for f in range(max(2, frames + frames % 2)):
        for i, v in enumerate(iso_values(args, step, f)):
            surfaces.SetValue(i, v)
        t0 = time.perf_counter()
        surfaces.Update()
        t1 = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        t2 = time.perf_counter()
        extract.append(1e3 * (t1 - t0))
        upload.append(1e3 * (t2 - t1))
    return extract, upload


def ray_distance(renderer, args, zbuffer):
    """Window depth (rows bottom-up, 1 where nothing was drawn) to mm along each pixel's ray,
    rows top-down, NaN where nothing was drawn."""
    w, h = args.size
    camera = renderer.GetActiveCamera()
    m = camera.GetCompositeProjectionTransformMatrix(w / h, -1, 1)  # world -> NDC, z in [-1, 1]
    to_world = np.linalg.inv(np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)]))
    z = np.asarray(zbuffer, dtype=np.float64).reshape(h, w)[::-1]
    y, x = np.mgrid[0:h, 0:w]
    ndc = np.stack([2 * (x + 0.5) / w - 1, 1 - 2 * (y + 0.5) / h, 2 * z - 1, np.ones_like(z)])
    p = np.tensordot(to_world, ndc.reshape(4, -1), axes=1)
    p = (p[:3] / p[3]).T
    eye = np.array(camera.GetPosition())
    if args.parallel_scale is not None:
        forward = np.array(camera.GetDirectionOfProjection())
        d = (p - eye) @ forward
    else:
        d = np.linalg.norm(p - eye, axis=1)
    d = d.reshape(h, w).astype(np.float32)
    d[z >= 1.0] = np.nan
    return d


def window_depth(vtk, window, renderer, args):
    from vtkmodules.util import numpy_support

    w, h = args.size
    z = vtk.vtkFloatArray()
    window.GetZbufferData(0, 0, w - 1, h - 1, z)
    return ray_distance(renderer, args, numpy_support.vtk_to_numpy(z))


def raycast_depth(vtk, window, renderer, mapper, args):
    """One more frame into the mapper's own buffers, whose depth image holds the surface's."""
    from vtkmodules.util import numpy_support

    mapper.RenderToImageOn()
    window.Render()
    image = vtk.vtkImageData()
    mapper.GetDepthImage(image)
    mapper.RenderToImageOff()
    return ray_distance(renderer, args, numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()))


def save_image(vtk, window, path):
    """Writes the PNG; returns the pixels that are not the black background."""
    from vtkmodules.util import numpy_support

    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    rgb = numpy_support.vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars())
    return int(np.count_nonzero(rgb.reshape(-1, 3).any(axis=1)))


def run(args):
    try:
        import vtkmodules.all as vtk
        from vtkmodules.vtkCommonCore import vtkSMPTools, vtkVersion
    except ImportError as e:
        return unavailable(args, f"VTK cannot be imported by {sys.executable}: {e} "
                                 "(apt-get install python3-vtk9)")
    if sys.platform.startswith("linux"):
        if not os.environ.get("DISPLAY"):
            return rerun_under_xvfb(args)
        if not display_opens():
            return unavailable(args, f"cannot open the X display {os.environ['DISPLAY']}")
    vtk.vtkObject.GlobalWarningDisplayOff()  # a failed context is reported below, once

    window = vtk.vtkRenderWindow()
    window.SetSize(*args.size)
    window.SetMultiSamples(0)
    if not window.SupportsOpenGL():
        return unavailable(args, f"no OpenGL context on DISPLAY={os.environ.get('DISPLAY')}")
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    renderer.TwoSidedLightingOn()  # as isocast, which lights both sides of a surface
    window.AddRenderer(renderer)

    image = make_image_data(vtk, args, load_raw(args))
    result = {"available": True, "mode": args.mode, "vtk_version": vtkVersion.GetVTKVersion(),
              "smp_backend": vtkSMPTools.GetBackend()}
    low, high = image.GetScalarRange()
    step = args.iso_step if args.iso_step is not None else 1e-3 * max(high - low, 1e-30)
    result["iso_step"] = step
    if args.mode == "raycast":
        mapper, volume = add_raycast_volume(vtk, renderer, image, args)
        set_camera(renderer, args)
        window.Render()  # makes the context, so the support check sees the real one
        if not mapper.IsRenderSupported(window, volume.GetProperty()):
            return unavailable(args, "vtkGPUVolumeRayCastMapper is not supported by this context")
        result["sample_distance"] = mapper.GetSampleDistance()
    else:
        t0 = time.perf_counter()
        surfaces = add_contour_mesh(vtk, renderer, image, args)
        surfaces.Update()
        result["first_extract_ms"] = 1e3 * (time.perf_counter() - t0)
        result["triangles"] = surfaces.GetOutput().GetNumberOfPolys()
        set_camera(renderer, args)

    frame_ms = time_frames(window, args.frames, args.warmup)
    result["renderer"] = gl_renderer_name(window)
    result.update(frame_ms=frame_ms, min_ms=min(frame_ms), median_ms=statistics.median(frame_ms),
                  timing="Render() + WaitForCompletion() (glFinish), after warm-up")
    if args.mode == "contour":
        extract_ms, upload_ms = time_new_contour(window, surfaces, args, step, args.frames)
        new_ms = [a + b for a, b in zip(extract_ms, upload_ms)]
        result.update(extract_ms=statistics.median(extract_ms), extract_min_ms=min(extract_ms),
                      extract_ms_all=extract_ms, upload_frame_ms=statistics.median(upload_ms))
    else:
        new_ms = time_new_raycast(window, volume.GetProperty(), args, step, args.frames)
    result.update(new_iso_ms_all=new_ms, new_iso_ms=statistics.median(new_ms),
                  new_iso_min_ms=min(new_ms),
                  new_iso_timing=f"isovalue(s) alternating V + {step:g} and V every frame")
    if args.depth and args.mode == "contour":  # before the grab, which may draw again
        depth = window_depth(vtk, window, renderer, args)
    hit_pixels = save_image(vtk, window, args.png)
    if args.depth:
        if args.mode == "raycast":
            depth = raycast_depth(vtk, window, renderer, mapper, args)
        depth.tofile(args.depth)
        result.update(depth_file=args.depth, depth_hit_pixels=int(np.count_nonzero(~np.isnan(depth))))
    result.update(hit_pixels=hit_pixels, blank=hit_pixels == 0, color=[SURFACE_GREY] * 3,
                  shading=SHADING)
    write_json(args.json, result)
    if hit_pixels == 0:
        print(f"vtk_peer: the {args.mode} image is blank (background only)", file=sys.stderr)
    return 0


def main(argv):
    args = parse_args(argv)
    if not raw_size_ok(args):
        return 2
    if os.path.exists(args.json):  # a failed run must not leave an old result behind
        os.remove(args.json)
    return run(args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
