#pragma once
// RAII handles for GL objects; each deletes its object when it goes out of scope (needs the context current).
#include <epoxy/gl.h>

#include <utility>

namespace lao::gl {

template <void (*Delete)(GLuint)> class Handle {
public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  GLuint id() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

private:
  GLuint id_ = 0;
};

inline void deleteTexture(GLuint id) {
  glDeleteTextures(1, &id);
}
inline void deleteBuffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
inline void deleteProgram(GLuint id) {
  glDeleteProgram(id);
}
using Texture = Handle<deleteTexture>;
using Buffer = Handle<deleteBuffer>;
using Program = Handle<deleteProgram>;

inline Texture newTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}
inline Buffer newBuffer() {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  return Buffer(id);
}

} // namespace lao::gl
