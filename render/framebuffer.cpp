#include "render/framebuffer.h"

#include "render/gl_program.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace panto::render {

namespace {
void check_complete(const GlFunctions& gl, const char* which) {
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("GL framebuffer (") + which +
                             ") incomplete, status 0x" + std::to_string(status));
}
}  // namespace

Framebuffer::Framebuffer(GlContext& context, int width_px, int height_px, int samples)
    : context_(context), width_px_(width_px), height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0)
    throw std::invalid_argument("framebuffer size = " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + ": must be positive");
  context_.make_current();
  const GlFunctions& gl = context_.gl();
  samples_ = std::clamp(samples, 1, std::max(1, context_.max_samples()));

  gl.GenFramebuffers(1, &draw_fbo_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  gl.GenRenderbuffers(1, &draw_colour_);
  gl.BindRenderbuffer(GL_RENDERBUFFER, draw_colour_);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0, GL_RGBA8,
                                    width_px, height_px);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, draw_colour_);
  gl.GenRenderbuffers(1, &draw_depth_);
  gl.BindRenderbuffer(GL_RENDERBUFFER, draw_depth_);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0,
                                    GL_DEPTH_COMPONENT24, width_px, height_px);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, draw_depth_);
  check_complete(gl, "draw");

  gl.GenFramebuffers(1, &resolve_fbo_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  gl.GenRenderbuffers(1, &resolve_colour_);
  gl.BindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width_px, height_px);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                             resolve_colour_);
  check_complete(gl, "resolve");
}

Framebuffer::~Framebuffer() {
  const GlFunctions& gl = context_.gl();
  gl.DeleteFramebuffers(1, &draw_fbo_);
  gl.DeleteFramebuffers(1, &resolve_fbo_);
  gl.DeleteRenderbuffers(1, &draw_colour_);
  gl.DeleteRenderbuffers(1, &draw_depth_);
  gl.DeleteRenderbuffers(1, &resolve_colour_);
}

void Framebuffer::begin(float red, float green, float blue) {
  const GlFunctions& gl = context_.gl();
  gl.BindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
  gl.Viewport(0, 0, width_px_, height_px_);
  gl.ClearColor(red, green, blue, 1.f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

cv::Mat Framebuffer::read_bgr() {
  const GlFunctions& gl = context_.gl();
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo_);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
  gl.BlitFramebuffer(0, 0, width_px_, height_px_, 0, 0, width_px_, height_px_,
                     GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
  // Mesa writes nothing to client memory until the queue is flushed.
  gl.Finish();
  cv::Mat rgba(height_px_, width_px_, CV_8UC4);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.ReadPixels(0, 0, width_px_, height_px_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  const GLenum error = gl.GetError();
  if (error != GL_NO_ERROR)
    throw std::runtime_error("GL error 0x" + std::to_string(error) + " during read-back");
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);  // GL rows are bottom-up
  return bgr;
}

TextureTarget::TextureTarget(GlContext& context, int width_px, int height_px)
    : context_(context), width_px_(width_px), height_px_(height_px) {
  const GlFunctions& gl = context_.gl();
  gl.GenTextures(1, &texture_);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_px, height_px, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.GenFramebuffers(1, &fbo_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture_, 0);
  check_complete(gl, "texture");
}

TextureTarget::~TextureTarget() {
  const GlFunctions& gl = context_.gl();
  gl.DeleteFramebuffers(1, &fbo_);
  gl.DeleteTextures(1, &texture_);
}

void TextureTarget::begin(float red, float green, float blue) {
  const GlFunctions& gl = context_.gl();
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl.Viewport(0, 0, width_px_, height_px_);
  gl.ClearColor(red, green, blue, 1.f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
}

void TextureTarget::draw_as_quad() {
  static const char* kVertex = R"(#version 330 core
in vec2 corner;
out vec2 uv;
void main() { uv = 0.5 * (corner + 1.0); gl_Position = vec4(corner, 0.0, 1.0); })";
  static const char* kFragment = R"(#version 330 core
in vec2 uv;
uniform sampler2D layer;
out vec4 colour;
void main() { colour = texture(layer, uv); })";
  const GlFunctions& gl = context_.gl();
  GlProgram program(context_, kVertex, kFragment, {"corner"});
  program.use();
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, texture_);
  gl.Uniform1i(program.uniform("layer"), 0);
  GlMesh quad(context_, {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1}, {2});
  quad.draw(GL_TRIANGLES);
}

}  // namespace panto::render
