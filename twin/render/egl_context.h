#pragma once
// One headless EGL context with desktop OpenGL (compatibility profile), current without any
// surface: what MuJoCo's fixed-function offscreen renderer needs on a machine without X.
#include <string>

namespace twinpick::render {

class EglContext {
 public:
  // Tries, in order (FACTS §3): every EGL device (eglQueryDevicesEXT +
  // eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT)), the Mesa surfaceless platform, the
  // default display. The first that initialises, binds EGL_OPENGL_API, creates a
  // compatibility-profile context and makes it current with EGL_NO_SURFACE wins, and is left
  // current on the calling thread. Throws std::runtime_error naming every attempt when all fail.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Make the context current on the calling thread (a no-op when it already is). Throws
  // std::runtime_error when EGL refuses (e.g. the context is current on another thread).
  void MakeCurrent() const;
  bool IsCurrent() const;

  // Which attempt worked, for logs: "device 0 (EGL_MESA_device_software)", "surfaceless", "default".
  const std::string& Path() const { return path_; }
  // GL_VERSION and GL_RENDERER of the context, e.g. "4.5 (Compatibility Profile) Mesa 22.3.6 / llvmpipe".
  const std::string& GlDescription() const { return gl_description_; }

  // The process-wide context shared by every OffscreenRenderer: created on first use (throws
  // like the constructor, every time, when EGL cannot start) and kept until the process exits
  // on purpose, because MuJoCo loads the GL function pointers once per process.
  static EglContext& Shared();

 private:
  void* display_ = nullptr;  // EGLDisplay (kept opaque so that this header needs no EGL)
  void* context_ = nullptr;  // EGLContext
  std::string path_;
  std::string gl_description_;
};

}  // namespace twinpick::render
