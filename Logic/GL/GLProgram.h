#pragma once
// Compute programs from the shader files in Resources/Shaders (embedded at build time; the folder named
// by $LAO_SHADER_DIR overrides them for development). `#include "name"` lines pull in other embedded
// files; C++ injects only #defines. Compile and link errors name the file and line with the driver's log.
#include "GLObjects.h"

#include <string>
#include <utility>
#include <vector>

namespace lao::gl {

// The shader text of `name` with its includes resolved and `defines` ("NAME value") after #version.
// Returns the source strings' file names through `files` (index = GLSL source-string number).
std::string shaderSource(const std::string& name, const std::vector<std::string>& defines,
                         std::vector<std::string>* files);

// Throws lao::Error("<file>:<line>: <driver message>...") when compiling or linking fails.
Program computeProgram(const std::string& name, const std::vector<std::string>& defines = {});
// Same, from a given text (tests feed broken shaders through this).
Program computeProgramFromText(const std::string& text, const std::string& name);

} // namespace lao::gl
