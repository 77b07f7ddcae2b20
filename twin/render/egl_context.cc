#include "twin/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace twinpick::render {
namespace {

// A readable name for the last EGL error.
std::string EglErrorName() {
  const EGLint code = eglGetError();
  switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: {
      char text[32];
      std::snprintf(text, sizeof(text), "EGL error 0x%04x", static_cast<unsigned>(code));
      return text;
    }
  }
}

// True when the space-separated extension list contains name exactly.
bool HasExtension(const char* list, const std::string& name) {
  if (list == nullptr) return false;
  const std::string all = std::string(" ") + list + " ";
  return all.find(" " + name + " ") != std::string::npos;
}

// A context that worked: display, context, and the GL strings read while it was current.
struct Opened {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string gl_description;
};

// Initialise dpy, bind desktop GL, create a compatibility context and make it current without
// a surface. On failure returns false with the reason in *why (the display is terminated).
bool OpenOnDisplay(EGLDisplay dpy, Opened* out, std::string* why) {
  if (dpy == EGL_NO_DISPLAY) {
    *why = "no display (" + EglErrorName() + ")";
    return false;
  }
  EGLint major = 0, minor = 0;
  if (eglInitialize(dpy, &major, &minor) != EGL_TRUE) {
    *why = "eglInitialize failed (" + EglErrorName() + ")";
    return false;
  }
  // Any failure below terminates the display again.
  auto fail = [&](const std::string& reason) {
    *why = reason;
    eglTerminate(dpy);
    return false;
  };
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return fail("eglBindAPI(EGL_OPENGL_API) failed (" + EglErrorName() + ")");

  // A config that renders desktop GL; the surface type does not matter (no surface is made).
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  const EGLint config_attribs_any[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE,
                                       EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (eglChooseConfig(dpy, config_attribs, &config, 1, &num_configs) != EGL_TRUE || num_configs < 1) {
    num_configs = 0;
    if (eglChooseConfig(dpy, config_attribs_any, &config, 1, &num_configs) != EGL_TRUE || num_configs < 1) {
      if (!HasExtension(eglQueryString(dpy, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
        return fail("no EGL config with EGL_OPENGL_BIT (" + EglErrorName() + ")");
      }
      config = EGL_NO_CONFIG_KHR;
    }
  }

  // Compatibility profile first (MuJoCo's renderer is fixed-function), then the driver default.
  const EGLint compat_attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
                                   EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, compat_attribs);
  if (ctx == EGL_NO_CONTEXT) ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) return fail("eglCreateContext failed (" + EglErrorName() + ")");
  if (eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx) != EGL_TRUE) {
    const std::string reason = "eglMakeCurrent(EGL_NO_SURFACE) failed (" + EglErrorName() + ")";
    eglDestroyContext(dpy, ctx);
    return fail(reason);
  }

  // MuJoCo needs GL >= 1.5 with framebuffer objects.
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  int gl_major = 0, gl_minor = 0;
  if (version == nullptr || std::sscanf(version, "%d.%d", &gl_major, &gl_minor) != 2 ||
      gl_major * 10 + gl_minor < 15) {
    const std::string reason = std::string("GL version too old or unknown: ") + (version ? version : "(null)");
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, ctx);
    return fail(reason);
  }
  out->display = dpy;
  out->context = ctx;
  out->gl_description = std::string(version) + " / " + (renderer ? renderer : "unknown renderer");
  return true;
}

// A short label for an EGL device: its DRM node, or "software" for Mesa's swrast device.
std::string DeviceLabel(EGLDeviceEXT device, int index) {
  std::string label = "device " + std::to_string(index);
  auto query = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query == nullptr) return label;
  const char* extensions = query(device, EGL_EXTENSIONS);
  if (HasExtension(extensions, "EGL_EXT_device_drm")) {
    const char* node = query(device, EGL_DRM_DEVICE_FILE_EXT);
    if (node != nullptr) return label + " (" + node + ")";
  }
  if (HasExtension(extensions, "EGL_MESA_device_software")) return label + " (EGL_MESA_device_software)";
  return label;
}

}  // namespace

EglContext::EglContext() {
  std::vector<std::string> attempts;  // one "path: reason" line per failed attempt
  const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  Opened opened;
  std::string why;

  // 1. EGL device enumeration: a GPU when there is one, else Mesa's software device.
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (query_devices == nullptr || get_platform_display == nullptr ||
      !HasExtension(client_ext, "EGL_EXT_platform_device")) {
    attempts.push_back("device enumeration: EGL_EXT_device_enumeration / EGL_EXT_platform_device not available");
  } else {
    EGLDeviceEXT devices[16];
    EGLint num_devices = 0;
    if (query_devices(16, devices, &num_devices) != EGL_TRUE || num_devices < 1) {
      attempts.push_back("device enumeration: eglQueryDevicesEXT found no device (" + EglErrorName() + ")");
    }
    for (int i = 0; i < num_devices; ++i) {
      const std::string label = DeviceLabel(devices[i], i);
      EGLDisplay dpy = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (OpenOnDisplay(dpy, &opened, &why)) {
        path_ = label;
        break;
      }
      attempts.push_back(label + ": " + why);
    }
  }

  // 2. Mesa's surfaceless platform.
  if (path_.empty()) {
    if (get_platform_display == nullptr || !HasExtension(client_ext, "EGL_MESA_platform_surfaceless")) {
      attempts.push_back("surfaceless: EGL_MESA_platform_surfaceless not available");
    } else {
      EGLDisplay dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (OpenOnDisplay(dpy, &opened, &why)) {
        path_ = "surfaceless";
      } else {
        attempts.push_back("surfaceless: " + why);
      }
    }
  }

  // 3. The default display (works where an X server or a vendor EGL provides one).
  if (path_.empty()) {
    if (OpenOnDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), &opened, &why)) {
      path_ = "default";
    } else {
      attempts.push_back("default display: " + why);
    }
  }

  // All failed: say what was tried.
  if (path_.empty()) {
    std::string message = "cannot start a headless EGL/OpenGL context; tried:";
    for (const std::string& a : attempts) message += "\n  - " + a;
    throw std::runtime_error(message);
  }
  display_ = opened.display;
  context_ = opened.context;
  gl_description_ = opened.gl_description;
}

EglContext::~EglContext() {
  // Release and destroy only the context: EGL displays are process-wide, and eglTerminate
  // would also destroy every other context on the same display.
  if (context_ == nullptr) return;
  if (IsCurrent()) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

bool EglContext::IsCurrent() const { return eglGetCurrentContext() == context_; }

void EglContext::MakeCurrent() const {
  if (IsCurrent()) return;
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    throw std::runtime_error("eglMakeCurrent failed for the " + path_ + " context (" + EglErrorName() +
                             "); is it current on another thread?");
  }
}

EglContext& EglContext::Shared() {
  // Created once and never destroyed (see the header); a failed start is retried next call.
  static std::mutex mutex;
  static EglContext* shared = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (shared == nullptr) shared = new EglContext();
  shared->MakeCurrent();
  return *shared;
}

}  // namespace twinpick::render
