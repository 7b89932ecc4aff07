#include "render/gl_objects.h"

namespace subdisp::gl {

namespace detail {
void deleteBuffer(GLuint n) { glDeleteBuffers(1, &n); }
void deleteVertexArray(GLuint n) { glDeleteVertexArrays(1, &n); }
void deleteTexture(GLuint n) { glDeleteTextures(1, &n); }
void deleteFramebuffer(GLuint n) { glDeleteFramebuffers(1, &n); }
void deleteRenderbuffer(GLuint n) { glDeleteRenderbuffers(1, &n); }
void deleteProgram(GLuint n) { glDeleteProgram(n); }
void deleteShader(GLuint n) { glDeleteShader(n); }
void deleteQuery(GLuint n) { glDeleteQueries(1, &n); }
}  // namespace detail

namespace {
const char* errorName(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
        case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
        case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
        case GL_STACK_OVERFLOW: return "GL_STACK_OVERFLOW";
        case GL_STACK_UNDERFLOW: return "GL_STACK_UNDERFLOW";
        default: return "GL error";
    }
}
}  // namespace

std::string takeErrors() {
    std::string s;
    // Bounded: a lost context can report errors forever.
    for (int i = 0; i < 16; ++i) {
        GLenum e = glGetError();
        if (e == GL_NO_ERROR) break;
        if (!s.empty()) s += ", ";
        s += errorName(e);
    }
    return s;
}

Status checkErrors(const std::string& what) {
    std::string e = takeErrors();
    if (e.empty()) return okStatus();
    return Error{what + ": " + e};
}

Result<Buffer> createBuffer(size_t bytes, const void* data, GLbitfield flags) {
    takeErrors();
    GLuint n = 0;
    glCreateBuffers(1, &n);
    Buffer b(n);
    if (!n) return Error{"cannot create a GL buffer"};
    // Zero-size storage is an error in GL; keep one byte so empty meshes work.
    glNamedBufferStorage(n, bytes ? static_cast<GLsizeiptr>(bytes) : 1, bytes ? data : nullptr, flags);
    if (std::string e = takeErrors(); !e.empty())
        return Error{"cannot allocate a GL buffer of " + std::to_string(bytes) + " bytes: " + e};
    return b;
}

Result<VertexArray> createVertexArray() {
    takeErrors();
    GLuint n = 0;
    glCreateVertexArrays(1, &n);
    VertexArray v(n);
    if (!n || !takeErrors().empty()) return Error{"cannot create a GL vertex array"};
    return v;
}

Result<Texture> createTexture(GLenum target) {
    takeErrors();
    GLuint n = 0;
    glCreateTextures(target, 1, &n);
    Texture t(n);
    if (!n || !takeErrors().empty()) return Error{"cannot create a GL texture"};
    return t;
}

Result<Framebuffer> createFramebuffer() {
    takeErrors();
    GLuint n = 0;
    glCreateFramebuffers(1, &n);
    Framebuffer f(n);
    if (!n || !takeErrors().empty()) return Error{"cannot create a GL framebuffer"};
    return f;
}

Result<Query> createQuery(GLenum target) {
    GLuint n = 0;
    glCreateQueries(target, 1, &n);
    if (!n) return Error{"cannot create a GL query"};
    return Query(n);
}

Result<Renderbuffer> createRenderbuffer(GLenum format, int width, int height, int samples) {
    takeErrors();
    GLuint n = 0;
    glCreateRenderbuffers(1, &n);
    Renderbuffer r(n);
    if (!n) return Error{"cannot create a GL renderbuffer"};
    if (samples > 0)
        glNamedRenderbufferStorageMultisample(n, samples, format, width, height);
    else
        glNamedRenderbufferStorage(n, format, width, height);
    if (std::string e = takeErrors(); !e.empty())
        return Error{"cannot allocate a " + std::to_string(width) + "x" + std::to_string(height) + " renderbuffer (" +
                     std::to_string(samples) + " samples): " + e};
    return r;
}

}  // namespace subdisp::gl
