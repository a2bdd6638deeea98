#include "gl/egl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <optional>
#include <vector>

#include "isocast/error.h"

namespace isocast::gl {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t len = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += len)
    if ((p == list || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return true;
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return "EGL error " + std::to_string(e);
  }
}

// Initialises `dpy` and makes an OpenGL 4.5 core context current on it, surfaceless.
// Returns the context, or nullptr with `why` set.
EGLContext try_display(EGLDisplay dpy, std::string& why) {
  if (dpy == EGL_NO_DISPLAY) {
    why = "no display";
    return nullptr;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    why = "eglInitialize failed (" + egl_error_name(eglGetError()) + ")";
    return nullptr;
  }
  const char* ext = eglQueryString(dpy, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_surfaceless_context")) {
    why = "EGL " + std::to_string(major) + "." + std::to_string(minor) +
          " without EGL_KHR_surfaceless_context";
    return nullptr;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "no desktop OpenGL API (eglBindAPI)";
    return nullptr;
  }
  EGLConfig config = nullptr;
  if (!has_extension(ext, "EGL_KHR_no_config_context")) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(dpy, attribs, &config, 1, &count) || count < 1) {
      why = "no EGL config for desktop OpenGL";
      return nullptr;
    }
  }
  const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                4,
                                EGL_CONTEXT_MINOR_VERSION,
                                5,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
  if (ctx == EGL_NO_CONTEXT) {
    why = "no OpenGL 4.5 core context (" + egl_error_name(eglGetError()) + ")";
    return nullptr;
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    why = "eglMakeCurrent failed (" + egl_error_name(eglGetError()) + ")";
    eglDestroyContext(dpy, ctx);
    return nullptr;
  }
  if (epoxy_gl_version() < 45) {
    why = "OpenGL " + std::to_string(epoxy_gl_version() / 10) + "." +
          std::to_string(epoxy_gl_version() % 10) + " is older than 4.5";
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, ctx);
    return nullptr;
  }
  return ctx;
}

bool device_is_software(EGLDeviceEXT device) {
  return has_extension(eglQueryDeviceStringEXT(device, EGL_EXTENSIONS), "EGL_MESA_device_software");
}

// The device behind a display of another platform (Mesa's surfaceless one is llvmpipe here).
bool display_is_software(EGLDisplay dpy, const char* client_extensions) {
  if (!has_extension(client_extensions, "EGL_EXT_device_query")) return false;
  EGLAttrib device = 0;
  if (!eglQueryDisplayAttribEXT(dpy, EGL_DEVICE_EXT, &device) || !device) return false;
  return device_is_software(reinterpret_cast<EGLDeviceEXT>(device));
}

const char* gl_text(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

}  // namespace

std::unique_ptr<EglContext> EglContext::create() {
  std::string tried;
  auto note = [&](const std::string& what, const std::string& why) {
    tried += (tried.empty() ? "" : "; ") + what + ": " + why;
  };
  // Client extensions: queried on EGL_NO_DISPLAY (EGL_EXT_client_extensions).
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  // `ctx` is current (try_display made it so): what it runs on is read now.
  auto made = [&](EGLDisplay dpy, EGLContext ctx, std::string platform,
                  std::optional<bool> software = std::nullopt) {
    std::unique_ptr<EglContext> c(new EglContext);
    c->display_ = dpy;
    c->context_ = ctx;
    c->platform_ = std::move(platform);
    c->software_device_ = software ? *software : display_is_software(dpy, client);
    c->renderer_ = gl_text(GL_RENDERER);
    c->description_ = c->renderer_ + ", OpenGL " + gl_text(GL_VERSION) + " (" + c->platform_ + ")";
    return c;
  };
  std::string why;

  // 1. The device platform: a GPU with no display server (NVIDIA's EGL, Mesa's devices).
  if (has_extension(client, "EGL_EXT_platform_device") &&
      has_extension(client, "EGL_EXT_device_enumeration")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(std::size_t(std::max(count, 0)));
    if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
    if (count <= 0) note("EGL device platform", "no devices");
    // GPUs before Mesa's software device (llvmpipe), which glvnd may list first.
    const bool query = has_extension(client, "EGL_EXT_device_query");
    auto software = [&](EGLint d) { return query && device_is_software(devices[d]); };
    for (bool want_software : {false, true})
      for (EGLint d = 0; d < count; ++d) {
        if (software(d) != want_software) continue;
        const std::string what =
            "EGL device " + std::to_string(d) + (want_software ? " (software)" : "");
        EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[d], nullptr);
        if (EGLContext ctx = try_display(dpy, why)) return made(dpy, ctx, what, want_software);
        note(what, why);
      }
  } else {
    note("EGL device platform", "EGL_EXT_platform_device not offered");
  }

  // 2. Mesa's surfaceless platform (llvmpipe, or a Mesa GPU driver with no display).
  if (has_extension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy =
        eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (EGLContext ctx = try_display(dpy, why)) return made(dpy, ctx, "EGL surfaceless (Mesa)");
    note("EGL_PLATFORM_SURFACELESS_MESA", why);
  } else {
    note("EGL_PLATFORM_SURFACELESS_MESA", "not offered");
  }

  // 3. Whatever the default display is (X11 or Wayland when one is running).
  {
    EGLDisplay dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (EGLContext ctx = try_display(dpy, why)) return made(dpy, ctx, "EGL default display");
    note("EGL default display", why);
  }
  throw InputError("no usable OpenGL 4.5 context through EGL (tried " + tried + ")");
}

EglContext::~EglContext() {
  // The display stays initialised: EGL displays are shared per device within the process, and
  // eglTerminate would pull it from under other contexts on it.
  if (eglGetCurrentContext() == context_)
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

void EglContext::make_current() const {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw InputError("cannot make the OpenGL context current on this thread (" +
                     egl_error_name(eglGetError()) + ")");
}

void EglContext::release() const {
  if (eglGetCurrentContext() == context_)
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

}  // namespace isocast::gl
