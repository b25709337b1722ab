#pragma once
// The GLSL of the LAO shading inside VTK's ray caster (Resources/Shaders/vtk_lao_shading_*.glsl), embedded
// at build time (cmake/EmbedFiles.cmake).
#include <vector>

namespace lao::vtk {
struct EmbeddedFile {
  const char* name;
  const char* text;
};
const std::vector<EmbeddedFile>& embeddedFiles();
} // namespace lao::vtk
