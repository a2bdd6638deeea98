"""isocast: isosurfaces of volume data by ray casting.

The plain ray caster (Method.Baseline) and the two-pass adaptive method of Belyaev et al.
(2018) (Method.TwoPass), with the C++ library's names. Volumes wrap numpy arrays without a copy
(Volume.from_numpy) or come from the C++ readers (load); renders return Frames whose images are
numpy arrays and whose stats are the CLI's --stats JSON as a dict.

    import numpy as np, isocast
    vol = isocast.Volume.from_numpy(array, spacing=(0.7, 0.7, 1.25))   # array[z, y, x]
    frame = isocast.render(vol, iso=[300], size=(512, 512), view="anterior")
    isocast.write_png("out.png", frame.color)

Bad input raises isocast.InputError (a ValueError) with the C++ message.
"""

import threading as _threading

from ._isocast import (  # noqa: F401
    DEFAULT_ADAPTIVE_N,
    HAS_GL,
    AdaptiveRenderer,
    ControllerParams,
    analyze_aux,
    BuiltinVolume,
    Camera,
    CameraParams,
    CopyWarning,
    Frame,
    InputError,
    Method,
    Renderer,
    RenderSettings,
    Series,
    Shading,
    Surface,
    View,
    ViewPreset,
    Volume,
    __version__,
    builtin_names,
    builtin_series,
    compare_frames,
    difference_image,
    gl_available,
    load,
    load_series,
    make_backend,
    make_builtin,
    make_cpu_renderer,
    make_gl_renderer,
    make_orbit_camera,
    pixel_class_names,
    read_depth,
    read_view,
    resolve_step,
    suggest_isovalues,
    view_from_json,
    write_depth,
    write_nrrd,
    write_png,
    write_view,
)

__all__ = [
    "HAS_GL", "AdaptiveRenderer", "ControllerParams", "analyze_aux", "BuiltinVolume", "Camera", "CameraParams", "CopyWarning", "Frame", "InputError",
    "Method", "Renderer", "RenderSettings", "Series", "Shading", "Surface", "View", "ViewPreset",
    "Volume", "builtin_names", "builtin_series", "compare_frames", "difference_image",
    "gl_available", "load", "load_series",
    "make_backend", "make_builtin", "make_cpu_renderer", "make_gl_renderer", "make_orbit_camera",
    "pixel_class_names", "read_depth", "read_view", "render", "resolve_step",
    "suggest_isovalues", "view_from_json", "write_depth", "write_nrrd", "write_png", "write_view",
]

# The CLI's colour for a suggested isovalue, and for numbers given without a colour.
_DEFAULT_COLOR = (0.9, 0.8, 0.7, 1.0)

_renderers = {}  # one per (backend, threads): a GL renderer keeps its context and volume
_renderers_lock = _threading.Lock()


def _renderer(backend, threads):
    if isinstance(backend, Renderer):
        return backend
    with _renderers_lock:
        r = _renderers.get((backend, threads))
        if r is None:
            r = _renderers[(backend, threads)] = make_backend(backend, threads)
        return r


def _surface(item):
    if isinstance(item, Surface):
        return item
    if isinstance(item, (int, float)):
        return Surface(float(item), _DEFAULT_COLOR)
    try:
        value, color = item
    except (TypeError, ValueError):
        raise InputError(
            f"iso {item!r}: expected a number, a Surface or a (value, (r, g, b[, a])) pair"
        ) from None
    return Surface(float(value), color)


def _method(method):
    if isinstance(method, Method):
        return method
    names = {"baseline": Method.Baseline, "twopass": Method.TwoPass, "two-pass": Method.TwoPass}
    if method not in names:
        raise InputError(f"method {method!r}: expected 'baseline' or 'twopass'")
    return names[method]


def _time_step(volume, time):
    """The Volume of step `time` of a Series or a 4-D numpy array [t, z, y, x]."""
    t = 0 if time is None else int(time)
    if isinstance(volume, Series):
        return volume.load(t)
    steps = volume.shape[0]
    if not -steps <= t < steps:
        raise InputError(f"time {t}: the 4-D array has {steps} steps, 0..{steps - 1}")
    return Volume.from_numpy(volume[t], name=f"numpy array step {t % steps}")


def render(volume, iso=None, size=(512, 512), view=None, azimuth=0.0, elevation=0.0, zoom=1.0,
           fov=30.0, orthographic=False, method=None, n=None, step=0.0, cull_footprint=4,
           refine_iterations=6, background=(0, 0, 0), threads=0, backend="auto", auto_frames=8,
           growth=True, skip=None, certify=None, intersect=None, compare_exact=False, time=None):
    """Renders one view of `volume` as `isocast render` does, and returns the Frame.

    volume: a Volume, a BuiltinVolume (its own surfaces are the default), or a time series: a
      Series (load_series, builtin_series) or a 4-D numpy array [t, z, y, x], of which step
      `time` (default 0) is drawn, as the CLI's --time.
    iso: isosurfaces, each a number (data units), a Surface, or (value, (r, g, b[, a]));
      None: the built-in's surfaces, or the first suggested isovalue as the CLI picks it.
    size: (width, height) in pixels.
    view: 'anterior', 'posterior', 'left', 'right', 'superior', 'inferior' or None; azimuth and
      elevation (degrees) then turn from it, as the CLI's --view, --azimuth, --elevation.
    zoom, fov, orthographic: the orbit camera (CameraParams).
    The defaults are the library's (RenderSettings(), as `isocast render` uses them): certified
    two-pass with skipping and the adaptive n, the plain ray caster's image bit for bit.
    skip: 'minmax' (skip what the volume's min-max pyramid proves empty: the same image, fewer
      samples) or 'none' (march every sample), as the CLI's --skip.
    intersect: 'exact' (the true isosurface of the trilinear field, solved per voxel cell; the
      default) or 'sampled' (samples every `step` mm, refined by bisection), as --intersect.
    compare_exact: also render the exact surface and put this frame's fidelity against it in
      frame.stats['fidelity']['vs_exact'] (as the CLI's --compare-exact).
    certify: True (each pixel starts where the pyramid proves its rays empty: exact) or False
      (the paper's method, lossy), as the CLI's --certify.
    method: 'twopass' or 'baseline' (or a Method); n, cull_footprint, growth: two-pass
      parameters (growth=False: the paper's two passes alone, as the CLI's --no-growth).
      n='auto': the adaptive controller, settling over up to `auto_frames` frames of this view
      (as the CLI's --n auto); the frame's stats then hold S, the lone and tooth counts, next_n.
    step: mm between samples (0: half the smallest spacing); refine_iterations: bisection steps.
    background: (r, g, b[, a]) in 0..1.
    threads: CPU threads (0: all).
    backend: 'cpu', 'gl', 'auto' or a Renderer; renderers are made once per name and reused.
    """
    surfaces = None
    if isinstance(volume, Series) or getattr(volume, "ndim", None) == 4:
        volume = _time_step(volume, time)
    elif time is not None:
        raise InputError("render: time= applies to a Series or a 4-D array [t, z, y, x]")
    if isinstance(volume, BuiltinVolume):
        if iso is None:
            surfaces = list(volume.surfaces)
        volume = volume.volume
    if not isinstance(volume, Volume):
        raise InputError(f"render: expected an isocast.Volume, got {type(volume).__name__}")
    if surfaces is None:
        if iso is None:
            suggested = suggest_isovalues(volume, 1)
            surfaces = [Surface(suggested[0], _DEFAULT_COLOR)] if suggested else []
        else:
            if isinstance(iso, (int, float, Surface)):
                iso = [iso]
            surfaces = [_surface(s) for s in iso]
    if not surfaces:  # the library's message names the CLI's --iso
        raise InputError("render: no isosurface given (pass iso=VALUE, e.g. iso=[300])"
                         if iso is not None else
                         "render: no isosurface given, and the volume holds a single value to "
                         "suggest none from (pass iso=VALUE)")

    width, height = size
    params = CameraParams(zoom=zoom, fov_deg=fov, orthographic=orthographic, width=int(width),
                          height=int(height))
    params.azimuth_deg, params.elevation_deg = azimuth, elevation
    if view is not None:  # the CLI's order: the preset, then the turn from it
        preset = CameraParams()
        preset.apply(view)
        params.azimuth_deg = azimuth + preset.azimuth_deg
        params.elevation_deg = min(90.0, max(-90.0, elevation + preset.elevation_deg))

    bg = tuple(background)
    defaults = RenderSettings()
    choose_method = method is None  # n='auto' may then take the skipping baseline (as the CLI)
    method = defaults.method if method is None else _method(method)
    if n is None:
        n = "auto" if DEFAULT_ADAPTIVE_N and method == Method.TwoPass else defaults.n
    auto = n == "auto"
    settings = RenderSettings(
        surfaces=surfaces,
        method=Method.TwoPass if auto else method,
        n=defaults.n if auto else n, cull_footprint=cull_footprint, step=step,
        refine_iterations=refine_iterations, background=bg if len(bg) == 4 else bg + (1.0,),
        growth=growth, skip=defaults.skip if skip is None else skip,
        certify=defaults.certify if certify is None else certify,
        intersect=defaults.intersect if intersect is None else intersect)
    renderer = _renderer(backend, threads)
    if not auto:
        frame = renderer.render(volume, params, settings)
    else:
        controller = ControllerParams()
        controller.choose_method = choose_method
        frame = AdaptiveRenderer(renderer, controller).settle(volume, params, settings, auto_frames)
    if compare_exact:
        renderer.compare_with_exact(volume, params, settings, frame)
    return frame
