// Offscreen render target: a multisampled colour + depth framebuffer resolved into a
// single-sample one for read-back. Multisampling is the anti-aliasing of every GL image.
#pragma once

#include <opencv2/core.hpp>

#include "render/gl_context.h"

namespace panto::render {

class Framebuffer {
 public:
  /// `samples` is clamped to the context's GL_MAX_SAMPLES; 1 disables multisampling.
  /// Throws std::invalid_argument for a non-positive size, std::runtime_error if the
  /// framebuffer is incomplete.
  Framebuffer(GlContext& context, int width_px, int height_px, int samples = 4);
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  /// Binds for drawing, sets the viewport and clears colour (RGB in 0..1) and depth.
  void begin(float red = 1.f, float green = 1.f, float blue = 1.f);
  /// Resolves, finishes and reads back: an 8-bit BGR image, top row first.
  cv::Mat read_bgr();

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  int samples() const { return samples_; }

 private:
  GlContext& context_;
  int width_px_, height_px_, samples_;
  GLuint draw_fbo_ = 0, draw_colour_ = 0, draw_depth_ = 0;
  GLuint resolve_fbo_ = 0, resolve_colour_ = 0;
};

/// Single-sample colour texture as a render target, to draw a layer that needs no
/// anti-aliasing once and paste it into a multisampled Framebuffer with draw_as_quad():
/// llvmpipe multisampling costs about 2× per filled triangle, so dense meshes whose
/// interior edges need no smoothing (2D colour maps) are drawn here instead.
class TextureTarget {
 public:
  TextureTarget(GlContext& context, int width_px, int height_px);
  ~TextureTarget();
  TextureTarget(const TextureTarget&) = delete;
  TextureTarget& operator=(const TextureTarget&) = delete;

  /// Binds for drawing, sets the viewport and clears to the colour (0..1).
  void begin(float red = 1.f, float green = 1.f, float blue = 1.f);
  /// Draws the texture over the whole viewport of the currently bound framebuffer.
  void draw_as_quad();

 private:
  GlContext& context_;
  int width_px_, height_px_;
  GLuint fbo_ = 0, texture_ = 0;
};

}  // namespace panto::render
