#pragma once
// Helpers the GL LAO passes share.
#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include <vector>

namespace lao::gl {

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
