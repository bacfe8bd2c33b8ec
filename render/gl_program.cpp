#include "render/gl_program.h"

#include <numeric>
#include <stdexcept>

namespace panto::render {

namespace {
GLuint compile(const GlFunctions& gl, GLenum type, const std::string& source) {
  const GLuint shader = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(shader, 1, &text, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
    gl.DeleteShader(shader);
    throw std::runtime_error(std::string("GL shader compilation failed: ") + log);
  }
  return shader;
}
}  // namespace

GlProgram::GlProgram(GlContext& context, const std::string& vertex_source,
                     const std::string& fragment_source,
                     const std::vector<std::string>& attributes)
    : context_(context) {
  const GlFunctions& gl = context_.gl();
  const GLuint vs = compile(gl, GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = compile(gl, GL_FRAGMENT_SHADER, fragment_source);
  program_ = gl.CreateProgram();
  gl.AttachShader(program_, vs);
  gl.AttachShader(program_, fs);
  for (std::size_t k = 0; k < attributes.size(); ++k)
    gl.BindAttribLocation(program_, static_cast<GLuint>(k), attributes[k].c_str());
  gl.LinkProgram(program_);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl.GetProgramInfoLog(program_, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GL program link failed: ") + log);
  }
}

GlProgram::~GlProgram() { context_.gl().DeleteProgram(program_); }

void GlProgram::use() const { context_.gl().UseProgram(program_); }

GLint GlProgram::uniform(const char* name) const {
  return context_.gl().GetUniformLocation(program_, name);
}

GlMesh::GlMesh(GlContext& context, const std::vector<float>& interleaved,
               const std::vector<int>& components, const std::vector<unsigned>& indices)
    : context_(context) {
  const GlFunctions& gl = context_.gl();
  const int stride = std::accumulate(components.begin(), components.end(), 0);
  if (stride <= 0 || interleaved.size() % static_cast<std::size_t>(stride) != 0)
    throw std::logic_error("GlMesh: vertex data size is not a multiple of the vertex stride");
  vertex_count_ = static_cast<GLsizei>(interleaved.size() / static_cast<std::size_t>(stride));
  index_count_ = static_cast<GLsizei>(indices.size());
  gl.GenVertexArrays(1, &vao_);
  gl.BindVertexArray(vao_);
  gl.GenBuffers(1, &vbo_);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                interleaved.data(), GL_STATIC_DRAW);
  std::size_t offset = 0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    gl.EnableVertexAttribArray(static_cast<GLuint>(k));
    gl.VertexAttribPointer(static_cast<GLuint>(k), components[k], GL_FLOAT, GL_FALSE,
                           stride * static_cast<GLsizei>(sizeof(float)),
                           reinterpret_cast<const void*>(offset * sizeof(float)));
    offset += static_cast<std::size_t>(components[k]);
  }
  if (!indices.empty()) {
    gl.GenBuffers(1, &ebo_);
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                  static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned)), indices.data(),
                  GL_STATIC_DRAW);
  }
  gl.BindVertexArray(0);
}

GlMesh::~GlMesh() {
  const GlFunctions& gl = context_.gl();
  gl.DeleteBuffers(1, &vbo_);
  if (ebo_ != 0) gl.DeleteBuffers(1, &ebo_);
  gl.DeleteVertexArrays(1, &vao_);
}

void GlMesh::draw(GLenum mode) const {
  const GlFunctions& gl = context_.gl();
  gl.BindVertexArray(vao_);
  if (index_count_ > 0)
    gl.DrawElements(mode, index_count_, GL_UNSIGNED_INT, nullptr);
  else if (vertex_count_ > 0)
    gl.DrawArrays(mode, 0, vertex_count_);
  gl.BindVertexArray(0);
}

GlColormapTexture::GlColormapTexture(GlContext& context, const std::vector<unsigned char>& rgb256)
    : context_(context) {
  if (rgb256.size() != 3 * 256) throw std::logic_error("colour map texture needs 256 RGB texels");
  const GlFunctions& gl = context_.gl();
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb256.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

GlColormapTexture::~GlColormapTexture() { context_.gl().DeleteTextures(1, &texture_); }

void GlColormapTexture::bind(int unit) const {
  const GlFunctions& gl = context_.gl();
  gl.ActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
  gl.BindTexture(GL_TEXTURE_2D, texture_);
}

}  // namespace panto::render
