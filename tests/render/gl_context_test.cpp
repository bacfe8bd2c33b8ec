#include "render/gl_context.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "render/framebuffer.h"

namespace panto::render {
namespace {

TEST(GlContext, OsmesaGivesACoreProfileOfAtLeast33) {
  auto ctx = make_gl_context({GlBackend::kOsmesa});
  GLint major = 0, minor = 0;
  ctx->gl().GetIntegerv(GL_MAJOR_VERSION, &major);
  ctx->gl().GetIntegerv(GL_MINOR_VERSION, &minor);
  EXPECT_GE(major * 10 + minor, 33) << ctx->description();
  GLint profile = 0;
  ctx->gl().GetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
}

// Clears a framebuffer to a colour and reads it back: the read-back path (resolve, finish,
// RGBA → BGR, row order) is what every image depends on.
void expect_clear_colour(GlContext& ctx) {
  Framebuffer fb(ctx, 40, 30, 4);
  fb.begin(1.f, 0.5f, 0.f);
  const cv::Mat img = fb.read_bgr();
  ASSERT_EQ(img.cols, 40);
  ASSERT_EQ(img.rows, 30);
  const cv::Vec3b px = img.at<cv::Vec3b>(12, 7);
  EXPECT_EQ(px[2], 255);        // R
  EXPECT_NEAR(px[1], 128, 1);   // G
  EXPECT_EQ(px[0], 0);          // B
}

TEST(GlContext, OsmesaFramebufferReadsBackTheClearColour) {
  auto ctx = make_gl_context({GlBackend::kOsmesa});
  expect_clear_colour(*ctx);
}

TEST(GlContext, EglSurfacelessWorksOrSaysWhyNot) {
  try {
    auto ctx = make_gl_context({GlBackend::kEglSurfaceless});
    expect_clear_colour(*ctx);
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("EGL surfaceless backend unavailable"), std::string::npos) << e.what();
    GTEST_SKIP() << e.what();
  }
}

TEST(GlContext, BackendNames) {
  EXPECT_EQ(parse_gl_backend("osmesa"), GlBackend::kOsmesa);
  EXPECT_EQ(parse_gl_backend("egl"), GlBackend::kEglSurfaceless);
  EXPECT_THROW(parse_gl_backend("glx"), std::invalid_argument);
}

}  // namespace
}  // namespace panto::render
