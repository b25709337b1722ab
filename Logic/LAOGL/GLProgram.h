#pragma once
// Compute programs from the shader files in Resources/Shaders (embedded at build time; the folder named
// by $LAO_SHADER_DIR overrides them for development). `#include "name"` lines pull in other embedded
// files; C++ injects only #defines and uniforms. Compile and link errors name the file and line with the
// driver's log; a uniform the program does not have names itself too.
#include "LAOGL/GLObjects.h"

#include <glm/glm.hpp>

#include <string>
#include <utility>
#include <vector>

namespace lao::gl {

// A linked program with checked uniform setters: a name that is not an active uniform of the program
// (misspelt, or never read by the shader so the compiler dropped it) throws lao::Error naming the uniform
// and the program, in every build type. Setters work without glUseProgram (glProgramUniform*).
class GLProgram {
public:
  GLProgram() = default;
  GLProgram(Program program, std::string name) : program_(std::move(program)), name_(std::move(name)) {}
  GLuint id() const { return program_.id(); }
  const std::string& name() const { return name_; }
  void use() const { glUseProgram(program_.id()); }

  GLint location(const char* uniform) const; // throws as above
  void set(const char* uniform, int v) const;
  void set(const char* uniform, float v) const;
  void set(const char* uniform, const glm::ivec2& v) const;
  void set(const char* uniform, const glm::ivec3& v) const;
  void set(const char* uniform, const glm::vec3& v) const;
  void set(const char* uniform, const glm::mat3& v) const;
  // Arrays from element 0; an empty vector sets nothing (the name is still checked).
  void set(const char* uniform, const std::vector<glm::vec3>& v) const;
  void set(const char* uniform, const std::vector<glm::vec4>& v) const;

private:
  Program program_;
  std::string name_;
};

// The shader text of `name` with its includes resolved and `defines` ("NAME value") after #version.
// Returns the source strings' file names through `files` (index = GLSL source-string number).
std::string shaderSource(const std::string& name, const std::vector<std::string>& defines,
                         std::vector<std::string>* files);

// Throws lao::Error("<file>:<line>: <driver message>...") when compiling or linking fails.
GLProgram computeProgram(const std::string& name, const std::vector<std::string>& defines = {});
// Same, from a given text whose #include lines name embedded files (tests feed shaders through this).
GLProgram computeProgramFromText(const std::string& text, const std::string& name);

} // namespace lao::gl
