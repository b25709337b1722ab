#include "LAOGL/GLContext.h"

#include "LAOCore/Error.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

namespace lao::gl {

namespace {
std::string eglError(const char* what) {
  return cat(what, " failed (EGL error 0x", std::hex, eglGetError(), ")");
}

EGLDisplay deviceDisplay(std::string* why) {
  if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration")) {
    *why = "EGL_EXT_device_enumeration not available";
    return EGL_NO_DISPLAY;
  }
  EGLDeviceEXT devices[16];
  EGLint n = 0;
  if (!eglQueryDevicesEXT(16, devices, &n) || n == 0) {
    *why = "no EGL devices";
    return EGL_NO_DISPLAY;
  }
  for (EGLint i = 0; i < n; ++i) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    EGLint major, minor;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  }
  *why = eglError("eglInitialize on every EGL device");
  return EGL_NO_DISPLAY;
}
// Every context of a device shares its EGLDisplay, and eglTerminate is not counted: the last context of a
// display terminates it (two pipelines in one process, each with its own context).
std::mutex displaysMutex;
std::map<EGLDisplay, int>& displayUsers() {
  static std::map<EGLDisplay, int> users;
  return users;
}
void holdDisplay(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(displaysMutex);
  ++displayUsers()[d];
}
void releaseDisplay(EGLDisplay d) {
  std::lock_guard<std::mutex> lock(displaysMutex);
  if (--displayUsers()[d] > 0) return;
  displayUsers().erase(d);
  eglTerminate(d);
}
} // namespace

bool faultInjected(const char* name) {
  const char* f = std::getenv("LAO_GL_FAULT");
  return f && std::strcmp(f, name) == 0;
}

bool softwareGLAsGPU() {
  const char* v = std::getenv("LAO_GL_AS_GPU");
  return v && std::strcmp(v, "1") == 0;
}

std::unique_ptr<HeadlessContext> HeadlessContext::create() {
  if (faultInjected("no-device"))
    throw Error("no headless OpenGL: device platform: no EGL devices; surfaceless platform: no display "
                "(LAO_GL_FAULT=no-device)");
  std::unique_ptr<HeadlessContext> c(new HeadlessContext);
  std::string whyDevice, whySurfaceless;
  EGLDisplay dpy = deviceDisplay(&whyDevice);
  c->info_.platform = "EGL device";
  if (dpy == EGL_NO_DISPLAY) {
    dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major, minor;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
      whySurfaceless = eglError("surfaceless eglInitialize");
      throw Error(cat("no headless OpenGL: device platform: ", whyDevice,
                      "; surfaceless platform: ", whySurfaceless));
    }
    c->info_.platform = "EGL surfaceless (Mesa)";
  }
  c->display_ = dpy;
  holdDisplay(dpy);
  if (!eglBindAPI(EGL_OPENGL_API)) throw Error(eglError("eglBindAPI(EGL_OPENGL_API)"));
  const bool impossible = faultInjected("context"); // a version no driver offers: the real failure path
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               impossible ? 9 : 4,
                               EGL_CONTEXT_MINOR_VERSION,
                               impossible ? 9 : 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // No surface: rendering goes to framebuffer objects (EGL_KHR_surfaceless_context, core in EGL 1.5).
  EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (ctx == EGL_NO_CONTEXT)
    throw Error(cat("OpenGL 4.3 core context on ", c->info_.platform, ": ", eglError("eglCreateContext")));
  c->context_ = ctx;
  c->makeCurrent();
  const GLInfo gl = currentInfo();
  c->info_.vendor = gl.vendor;
  c->info_.renderer = gl.renderer;
  c->info_.version = gl.version;
  c->info_.major = gl.major;
  c->info_.minor = gl.minor;
  c->info_.max3DTextureSize = gl.max3DTextureSize;
  return c;
}

HeadlessContext::~HeadlessContext() {
  if (display_) {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_) eglDestroyContext(display_, context_);
    releaseDisplay(display_);
  }
}

void HeadlessContext::makeCurrent() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw Error(eglError("eglMakeCurrent"));
}

GLInfo currentInfo() {
  GLInfo i;
  auto str = [](GLenum e) {
    const GLubyte* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
  };
  i.vendor = str(GL_VENDOR);
  i.renderer = str(GL_RENDERER);
  i.version = str(GL_VERSION);
  const int v = epoxy_gl_version();
  i.major = v / 10;
  i.minor = v % 10;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &i.max3DTextureSize);
  return i;
}

int max3DTextureSide() {
  if (faultInjected("texture-size")) return 16;
  int largest = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &largest);
  if (const char* v = std::getenv("LAO_GL_MAX_3D_TEXTURE")) {
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (end == v || *end || n < 16)
      throw Error(cat("LAO_GL_MAX_3D_TEXTURE='", v, "': expected a whole number of texels, at least 16"));
    largest = static_cast<int>(std::min<long>(largest, n));
  }
  return largest;
}

void checkCapabilities(int w, int h, int d) {
  const GLInfo i = currentInfo();
  if (epoxy_is_desktop_gl() == 0 || i.major * 10 + i.minor < 43)
    throw Error(cat("OpenGL ", i.version, " (", i.renderer,
                    "): LAO needs desktop OpenGL 4.3 or newer for compute shaders"));
  const int need = std::max({w, h, d}), largest = max3DTextureSide();
  if (need > largest)
    throw Error(cat("volume of ", w, "x", h, "x", d, " voxels exceeds the largest 3D texture of ", i.renderer,
                    " (", largest, " per side)"));
}

} // namespace lao::gl
