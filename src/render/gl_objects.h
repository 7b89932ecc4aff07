// Move-only RAII owners of OpenGL object names (STYLE.md §7).
//
// Contract:
// * Each owner holds either 0 ("empty") or one name it created; the
//   destructor deletes it. Owners are movable (the source becomes empty) and
//   not copyable: two owners of one name would delete it twice.
// * Construction goes through the create*() functions, which return an
//   empty owner when GL reports an error, so a half-made object is never
//   handed out. Creating or destroying needs the context that made the name
//   to be current; destroying after that context is gone is a bug.
// * Everything uses the GL 4.5 direct-state-access entry points, so no
//   binding is disturbed by creation.
#pragma once

#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "core/result.h"

namespace subdisp::gl {

// One name and the function that deletes it (glDeleteBuffers & co. take a
// count and an array; programs and shaders take the name).
template <void (*Delete)(GLuint)>
class Handle {
public:
    Handle() = default;
    explicit Handle(GLuint name) : name_(name) {}
    ~Handle() { reset(); }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : name_(std::exchange(o.name_, 0)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            name_ = std::exchange(o.name_, 0);
        }
        return *this;
    }
    GLuint id() const { return name_; }
    explicit operator bool() const { return name_ != 0; }
    void reset() {
        if (name_) Delete(name_);
        name_ = 0;
    }

private:
    GLuint name_ = 0;
};

namespace detail {
void deleteBuffer(GLuint n);
void deleteVertexArray(GLuint n);
void deleteTexture(GLuint n);
void deleteFramebuffer(GLuint n);
void deleteRenderbuffer(GLuint n);
void deleteProgram(GLuint n);
void deleteShader(GLuint n);
void deleteQuery(GLuint n);
}  // namespace detail

using Buffer = Handle<detail::deleteBuffer>;
using VertexArray = Handle<detail::deleteVertexArray>;
using Texture = Handle<detail::deleteTexture>;
using Framebuffer = Handle<detail::deleteFramebuffer>;
using Renderbuffer = Handle<detail::deleteRenderbuffer>;
using Program = Handle<detail::deleteProgram>;
using Shader = Handle<detail::deleteShader>;
using Query = Handle<detail::deleteQuery>;

// An immutable-storage buffer holding `bytes` bytes copied from `data`
// (data may be null: uninitialised storage). flags as glNamedBufferStorage.
Result<Buffer> createBuffer(size_t bytes, const void* data, GLbitfield flags = 0);
Result<VertexArray> createVertexArray();
// A texture of `target` (GL_TEXTURE_2D, GL_TEXTURE_CUBE_MAP, ...) with no
// storage yet; the caller allocates it with glTextureStorage*.
Result<Texture> createTexture(GLenum target);
Result<Framebuffer> createFramebuffer();
// A query object of `target` (GL_PRIMITIVES_GENERATED, GL_TIME_ELAPSED, ...).
Result<Query> createQuery(GLenum target);
// Storage of `samples` (0 = single-sampled) samples of `format`.
Result<Renderbuffer> createRenderbuffer(GLenum format, int width, int height, int samples);

// Drains glGetError. Returns "" when there was no error, else the names of
// the errors ("GL_INVALID_ENUM, GL_OUT_OF_MEMORY").
std::string takeErrors();
// An Error "what: GL_..." when GL has recorded an error since the last call.
Status checkErrors(const std::string& what);

}  // namespace subdisp::gl
