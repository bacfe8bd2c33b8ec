// Core-profile OpenGL entry points, loaded at run time from the context's GetProcAddress.
// No libGL is linked: with Mesa, a libGL loaded before libOSMesa turns every call into a
// silent no-op, so each backend hands its own loader to load_gl_functions().
#pragma once

#include <GL/glcorearb.h>

#include <functional>

namespace panto::render {

// glcorearb.h declares no pointer types for the GL 1.1 functions.
using GlDrawArraysFn = void(APIENTRYP)(GLenum mode, GLint first, GLsizei count);
using GlDrawElementsFn = void(APIENTRYP)(GLenum mode, GLsizei count, GLenum type,
                                         const void* indices);
using GlGenTexturesFn = void(APIENTRYP)(GLsizei n, GLuint* textures);
using GlBindTextureFn = void(APIENTRYP)(GLenum target, GLuint texture);
using GlDeleteTexturesFn = void(APIENTRYP)(GLsizei n, const GLuint* textures);

// X(type, name): the subset of GL 3.3 core that the renderers use.
#define PANTO_GL_FUNCTION_LIST(X)                                 \
  X(PFNGLGETERRORPROC, GetError)                                  \
  X(PFNGLGETSTRINGPROC, GetString)                                \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                            \
  X(PFNGLVIEWPORTPROC, Viewport)                                  \
  X(PFNGLCLEARCOLORPROC, ClearColor)                              \
  X(PFNGLCLEARPROC, Clear)                                        \
  X(PFNGLENABLEPROC, Enable)                                      \
  X(PFNGLDISABLEPROC, Disable)                                    \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                \
  X(PFNGLFINISHPROC, Finish)                                      \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                            \
  X(PFNGLREADPIXELSPROC, ReadPixels)                              \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                              \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                    \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                    \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)              \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)      \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)    \
  X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)          \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                  \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                  \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)            \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)            \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                    \
  X(PFNGLCREATESHADERPROC, CreateShader)                          \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                          \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                        \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                            \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                  \
  X(PFNGLDELETESHADERPROC, DeleteShader)                          \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                        \
  X(PFNGLATTACHSHADERPROC, AttachShader)                          \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)              \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                            \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                          \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                        \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                              \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)              \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                                \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                                \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                  \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                  \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                    \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                    \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)              \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                              \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                              \
  X(PFNGLBUFFERDATAPROC, BufferData)                              \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                        \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)            \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)    \
  X(GlDrawArraysFn, DrawArrays)                              \
  X(GlDrawElementsFn, DrawElements)                          \
  X(GlGenTexturesFn, GenTextures)                            \
  X(GlBindTextureFn, BindTexture)                            \
  X(GlDeleteTexturesFn, DeleteTextures)                      \
  X(PFNGLTEXIMAGE2DPROC, TexImage2D)                              \
  X(PFNGLTEXPARAMETERIPROC, TexParameteri)                        \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)

/// Function table for one GL context; members are named as the GL function without "gl".
struct GlFunctions {
#define PANTO_GL_DECLARE(type, name) type name = nullptr;
  PANTO_GL_FUNCTION_LIST(PANTO_GL_DECLARE)
#undef PANTO_GL_DECLARE
};

using GlProcLoader = std::function<void*(const char* name)>;

/// Fills every entry through `loader`; throws std::runtime_error naming the first missing one.
GlFunctions load_gl_functions(const GlProcLoader& loader);

}  // namespace panto::render
