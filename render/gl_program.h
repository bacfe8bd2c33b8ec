// Small RAII helpers over GL objects: a linked shader program and a vertex array with its
// buffers. Vertex data are float attributes, one interleaved buffer per draw.
#pragma once

#include <string>
#include <vector>

#include "render/gl_context.h"

namespace panto::render {

class GlProgram {
 public:
  /// Compiles and links; `attributes` are bound to locations 0, 1, 2, ... in order.
  /// Throws std::runtime_error with the compiler log on failure.
  GlProgram(GlContext& context, const std::string& vertex_source,
            const std::string& fragment_source, const std::vector<std::string>& attributes);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void use() const;
  GLint uniform(const char* name) const;

 private:
  GlContext& context_;
  GLuint program_ = 0;
};

/// One interleaved float vertex buffer with an optional uint32 index buffer.
class GlMesh {
 public:
  /// `components[k]` floats per vertex for attribute location k.
  GlMesh(GlContext& context, const std::vector<float>& interleaved,
         const std::vector<int>& components, const std::vector<unsigned>& indices = {});
  ~GlMesh();
  GlMesh(const GlMesh&) = delete;
  GlMesh& operator=(const GlMesh&) = delete;

  void draw(GLenum mode) const;

 private:
  GlContext& context_;
  GLuint vao_ = 0, vbo_ = 0, ebo_ = 0;
  GLsizei vertex_count_ = 0, index_count_ = 0;
};

/// A 256×1 RGB texture holding a colour map, sampled by the scalar shaders.
class GlColormapTexture {
 public:
  GlColormapTexture(GlContext& context, const std::vector<unsigned char>& rgb256);
  ~GlColormapTexture();
  GlColormapTexture(const GlColormapTexture&) = delete;
  GlColormapTexture& operator=(const GlColormapTexture&) = delete;
  void bind(int unit) const;

 private:
  GlContext& context_;
  GLuint texture_ = 0;
};

}  // namespace panto::render
