#pragma once
// Shader sources embedded at build time (cmake/EmbedFiles.cmake).
#include <string>
#include <vector>

namespace lao::gl {
struct EmbeddedFile {
  const char* name;
  const char* text;
};
const std::vector<EmbeddedFile>& embeddedFiles();
} // namespace lao::gl
