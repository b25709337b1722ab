#pragma once
// Headless OpenGL contexts and the capability check. The GL classes of LAO only need *a* current context
// (>= 4.3 core); this one is for the CLI and the tests, the VTK/Qt layer brings its own.
#include <memory>
#include <string>

namespace lao::gl {

struct GLInfo {
  std::string platform; // "EGL device" or "EGL surfaceless (Mesa)"
  std::string vendor, renderer, version;
  int major = 0, minor = 0;
  int max3DTextureSize = 0;
};

class HeadlessContext {
public:
  // EGL device platform first (NVIDIA and Mesa), then EGL_PLATFORM_SURFACELESS_MESA; an OpenGL 4.3 core
  // context made current on this thread. Throws lao::Error saying what each attempt answered.
  static std::unique_ptr<HeadlessContext> create();
  ~HeadlessContext();
  void makeCurrent();
  const GLInfo& info() const { return info_; }

private:
  HeadlessContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  GLInfo info_;
};

// Info about the current context.
GLInfo currentInfo();
// The largest 3D texture side LAO uses on the current context: GL_MAX_3D_TEXTURE_SIZE, lowered by
// LAO_GL_MAX_3D_TEXTURE=<n> (tests force the packed atlas into several textures with it) and by the
// texture-size fault (16). Read at every call.
int max3DTextureSide();
// Throws lao::Error unless the current context is OpenGL >= 4.3 with compute shaders and can hold a 3D
// texture of the given size; the message names what is missing and what was found.
void checkCapabilities(int width, int height, int depth);

// The GL failure paths, forced for tests through the environment: LAO_GL_FAULT=<name> makes that step fail
// for real where it can (context: an OpenGL 9.9 context is requested; shader: the compiler gets a line that
// is not GLSL) and reports the failure it stands for otherwise (no-device: no EGL display; out-of-memory:
// GL_OUT_OF_MEMORY after an upload; texture-size: a largest 3D texture of 16). Each failure is a lao::Error
// the pipeline falls back from (engine auto) or passes on (engine gl).
bool faultInjected(const char* name);
// LAO_GL_AS_GPU=1: engine auto takes a software OpenGL (llvmpipe) like a GPU, so the tests reach the GL
// fallbacks on machines without one.
bool softwareGLAsGPU();

} // namespace lao::gl
