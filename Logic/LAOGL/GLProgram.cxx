#include "LAOGL/GLProgram.h"

#include "LAOCore/Error.h"
#include "LAOGL/EmbeddedFiles.h"
#include "LAOGL/GLContext.h"

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>

namespace lao::gl {

namespace {
std::string fileText(const std::string& name) {
  if (const char* dir = std::getenv("LAO_SHADER_DIR")) { // development override: read from disk
    std::ifstream in(std::string(dir) + "/" + name);
    if (in) {
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }
  }
  for (const EmbeddedFile& f : embeddedFiles())
    if (name == f.name) return f.text;
  throw Error(cat("shader file '", name, "' is not among the embedded shaders"));
}

// Appends `text` (source string `name`) to out with its #include lines replaced by the files they name.
void expand(const std::string& name, const std::string& text, std::vector<std::string>* files,
            std::ostringstream& out, int depth) {
  if (depth > 8) throw Error(cat("shader include nesting too deep at '", name, "'"));
  const int index = static_cast<int>(files->size());
  files->push_back(name);
  std::istringstream in(text);
  static const std::regex include("^\\s*#\\s*include\\s+\"([^\"]+)\"\\s*$");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::smatch m;
    if (std::regex_match(line, m, include)) {
      out << "#line 1 " << files->size() << "\n";
      expand(m[1].str(), fileText(m[1].str()), files, out, depth + 1);
      out << "#line " << number + 1 << " " << index << "\n";
    } else {
      out << line << "\n";
    }
  }
}

// Driver logs say "<source>:<line>(<col>)" (Mesa) or "<source>(<line>)" (NVIDIA): put file names in.
std::string nameLog(const std::string& log, const std::vector<std::string>& files) {
  std::string out = log;
  for (int i = static_cast<int>(files.size()) - 1; i >= 0; --i)
    out =
        std::regex_replace(out, std::regex("(^|\\n)" + std::to_string(i) + "([:(])"), "$1" + files[i] + "$2");
  return out;
}

// The compiler's log in one line for the user: its first message; the whole log is the error's detail.
std::string firstLine(const std::string& log) {
  const std::string line = log.substr(0, log.find('\n'));
  return line.empty() ? std::string("no log") : line;
}

GLProgram compile(std::string text, const std::vector<std::string>& files) {
  if (faultInjected("shader")) // the real compiler fails on it (LAO_GL_FAULT, GLContext.h)
    text.insert(text.find('\n') + 1, "this line is not GLSL (LAO_GL_FAULT=shader);\n");
  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  const char* src = text.c_str();
  glShaderSource(shader, 1, &src, nullptr);
  glCompileShader(shader);
  GLint ok = 0, length = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  if (!ok) {
    glDeleteShader(shader);
    const std::string named = nameLog(log.c_str(), files);
    throw Error(cat("compiling shader ", files.front(), " failed: ", firstLine(named)), named);
  }
  Program p(glCreateProgram());
  glAttachShader(p.id(), shader);
  glLinkProgram(p.id());
  glDeleteShader(shader); // stays alive while attached
  glGetProgramiv(p.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    glGetProgramiv(p.id(), GL_INFO_LOG_LENGTH, &length);
    std::string plog(static_cast<std::size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(p.id(), length, nullptr, plog.data());
    const std::string named = nameLog(plog.c_str(), files);
    throw Error(cat("linking shader ", files.front(), " failed: ", firstLine(named)), named);
  }
  return GLProgram(std::move(p), files.front());
}
} // namespace

std::string shaderSource(const std::string& name, const std::vector<std::string>& defines,
                         std::vector<std::string>* files) {
  std::ostringstream body;
  expand(name, fileText(name), files, body, 0);
  // The #version line must come first; defines go right after it, then #line restores the numbering.
  std::string text = body.str();
  const auto eol = text.find('\n');
  if (text.rfind("#version", 0) != 0) throw Error(cat("shader '", name, "' does not start with #version"));
  std::string head = text.substr(0, eol + 1);
  for (const std::string& d : defines) head += "#define " + d + "\n";
  return head + "#line 2 0\n" + text.substr(eol + 1);
}

GLProgram computeProgram(const std::string& name, const std::vector<std::string>& defines) {
  std::vector<std::string> files;
  return compile(shaderSource(name, defines, &files), files);
}

GLProgram computeProgramFromText(const std::string& text, const std::string& name) {
  std::vector<std::string> files;
  std::ostringstream body;
  expand(name, text, &files, body, 0);
  return compile(body.str(), files);
}

GLint GLProgram::location(const char* uniform) const {
  const GLint at = glGetUniformLocation(program_.id(), uniform);
  if (at < 0)
    throw Error(cat("uniform '", uniform, "' is not an active uniform of ",
                    name_.empty() ? "the program" : name_, " (misspelt, or unused by the shader)"));
  return at;
}

void GLProgram::set(const char* uniform, int v) const {
  glProgramUniform1i(program_.id(), location(uniform), v);
}
void GLProgram::set(const char* uniform, float v) const {
  glProgramUniform1f(program_.id(), location(uniform), v);
}
void GLProgram::set(const char* uniform, const glm::ivec2& v) const {
  glProgramUniform2i(program_.id(), location(uniform), v.x, v.y);
}
void GLProgram::set(const char* uniform, const glm::ivec3& v) const {
  glProgramUniform3i(program_.id(), location(uniform), v.x, v.y, v.z);
}
void GLProgram::set(const char* uniform, const glm::vec3& v) const {
  glProgramUniform3fv(program_.id(), location(uniform), 1, &v[0]);
}
void GLProgram::set(const char* uniform, const glm::mat3& v) const {
  glProgramUniformMatrix3fv(program_.id(), location(uniform), 1, GL_FALSE, &v[0][0]);
}
void GLProgram::set(const char* uniform, const std::vector<glm::vec3>& v) const {
  const GLint at = location(uniform);
  if (!v.empty()) glProgramUniform3fv(program_.id(), at, static_cast<GLsizei>(v.size()), &v[0].x);
}
void GLProgram::set(const char* uniform, const std::vector<glm::vec4>& v) const {
  const GLint at = location(uniform);
  if (!v.empty()) glProgramUniform4fv(program_.id(), at, static_cast<GLsizei>(v.size()), &v[0].x);
}

} // namespace lao::gl
