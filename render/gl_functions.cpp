#include "render/gl_functions.h"

#include <stdexcept>
#include <string>

namespace panto::render {

GlFunctions load_gl_functions(const GlProcLoader& loader) {
  GlFunctions gl;
#define PANTO_GL_LOAD(type, name)                                                          \
  gl.name = reinterpret_cast<type>(loader("gl" #name));                                  \
  if (gl.name == nullptr)                                                                \
    throw std::runtime_error("OpenGL function gl" #name " is not provided by the context");
  PANTO_GL_FUNCTION_LIST(PANTO_GL_LOAD)
#undef PANTO_GL_LOAD
  return gl;
}

}  // namespace panto::render
