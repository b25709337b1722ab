#pragma once
// Helpers the progressive GL passes share.
#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include <chrono>
#include <vector>

namespace lao::gl {

// Progressive refinement under a time budget: as many single-direction dispatches as fit in `seconds`
// (at least one while directions remain), each finished before the clock is read.
template <typename Pass> int stepWithin(Pass& pass, double seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  int ran = 0;
  while (pass.directionsDone() < pass.directionCount()) {
    pass.addDirections(1);
    glFinish(); // timing needs the work done, not queued
    ++ran;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= seconds) break;
  }
  return ran;
}

// RGB of a float (RGBA32F or RGBA16F) texture's texels, after the image stores that wrote them.
inline std::vector<glm::vec3> readRGB(GLuint texture, std::size_t texels) {
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
  std::vector<glm::vec4> rgba(texels);
  glGetTextureImage(texture, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(glm::vec4)),
                    rgba.data());
  std::vector<glm::vec3> out(texels);
  for (std::size_t i = 0; i < texels; ++i) out[i] = glm::vec3(rgba[i]);
  return out;
}

} // namespace lao::gl
