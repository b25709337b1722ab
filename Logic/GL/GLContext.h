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
// Throws lao::Error unless the current context is OpenGL >= 4.3 with compute shaders and can hold a 3D
// texture of the given size; the message names what is missing and what was found.
void checkCapabilities(int width, int height, int depth);

} // namespace lao::gl
