// A tiny OpenGL 3.3 core function loader for the display code, so one source works with any
// context: the viewer passes glfwGetProcAddress, the OSMesa test passes OSMesaGetProcAddress
// (linking libGL directly would route calls past an OSMesa context: PLATFORM.md).
#pragma once

#include <GL/glcorearb.h>

namespace tauview::gl {

// glcorearb.h has no pointer types for the GL 1.0/1.1 entry points: declare those here.
typedef void(APIENTRYP PFNGLGENTEXTURESPROC_)(GLsizei n, GLuint* textures);
typedef void(APIENTRYP PFNGLDELETETEXTURESPROC_)(GLsizei n, const GLuint* textures);
typedef void(APIENTRYP PFNGLBINDTEXTUREPROC_)(GLenum target, GLuint texture);
typedef void(APIENTRYP PFNGLTEXSUBIMAGE2DPROC_)(GLenum target, GLint level, GLint x, GLint y, GLsizei w, GLsizei h,
                                                GLenum format, GLenum type, const void* pixels);
typedef void(APIENTRYP PFNGLDRAWARRAYSPROC_)(GLenum mode, GLint first, GLsizei count);

#define TAUVIEW_GL_FUNCTIONS(X)                                                                      \
  X(PFNGLGETERRORPROC, GetError) X(PFNGLGETSTRINGPROC, GetString) X(PFNGLVIEWPORTPROC, Viewport)     \
  X(PFNGLCLEARCOLORPROC, ClearColor) X(PFNGLCLEARPROC, Clear) X(PFNGLDISABLEPROC, Disable)          \
  X(PFNGLPIXELSTOREIPROC, PixelStorei) X(PFNGLREADPIXELSPROC, ReadPixels)                           \
  X(PFNGLGETINTEGERVPROC, GetIntegerv) X(PFNGLGENTEXTURESPROC_, GenTextures)                          \
  X(PFNGLDELETETEXTURESPROC_, DeleteTextures) X(PFNGLBINDTEXTUREPROC_, BindTexture)                   \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture) X(PFNGLTEXIMAGE2DPROC, TexImage2D)                        \
  X(PFNGLTEXSUBIMAGE2DPROC_, TexSubImage2D) X(PFNGLTEXPARAMETERIPROC, TexParameteri)                 \
  X(PFNGLCREATESHADERPROC, CreateShader) X(PFNGLSHADERSOURCEPROC, ShaderSource)                     \
  X(PFNGLCOMPILESHADERPROC, CompileShader) X(PFNGLGETSHADERIVPROC, GetShaderiv)                      \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) X(PFNGLDELETESHADERPROC, DeleteShader)             \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram) X(PFNGLATTACHSHADERPROC, AttachShader)                   \
  X(PFNGLLINKPROGRAMPROC, LinkProgram) X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                        \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog) X(PFNGLDELETEPROGRAMPROC, DeleteProgram)         \
  X(PFNGLUSEPROGRAMPROC, UseProgram) X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)             \
  X(PFNGLUNIFORM1IPROC, Uniform1i) X(PFNGLUNIFORM3FPROC, Uniform3f)                                 \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)         \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) X(PFNGLDRAWARRAYSPROC_, DrawArrays)             \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)         \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                                 \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)                                             \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                         \
  X(PFNGLENABLEPROC, Enable) X(PFNGLSCISSORPROC, Scissor) X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)

#define TAUVIEW_GL_DECLARE(type, name) extern type name;
TAUVIEW_GL_FUNCTIONS(TAUVIEW_GL_DECLARE)
#undef TAUVIEW_GL_DECLARE

using ProcLoader = void* (*)(const char* name);
// Loads every entry point. Returns the name of the first one missing, or nullptr on success.
const char* load(ProcLoader loader);

}  // namespace tauview::gl
