#include "render/text.h"

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace panto::render {

namespace {
cv::freetype::FreeType2& font() {
  // One FreeType face per thread: cv::freetype objects are not thread-safe.
  thread_local cv::Ptr<cv::freetype::FreeType2> face = [] {
    const std::string path = font_path();
    if (!std::filesystem::exists(path))
      throw std::runtime_error("font file " + path + " not found (set PANTO_FONT)");
    auto ft = cv::freetype::createFreeType2();
    ft->loadFontData(path, 0);
    return ft;
  }();
  return *face;
}

cv::Point aligned_origin(cv::Point anchor, cv::Size size, int baseline, HAlign h, VAlign v) {
  int x = anchor.x;
  if (h == HAlign::kCenter) x -= size.width / 2;
  if (h == HAlign::kRight) x -= size.width;
  // putText with bottomLeftOrigin=true puts the baseline at y.
  int y = anchor.y;
  if (v == VAlign::kTop) y += size.height;
  if (v == VAlign::kMiddle) y += size.height / 2;
  y -= baseline;
  return {x, y};
}
}  // namespace

std::string font_path() {
  if (const char* env = std::getenv("PANTO_FONT"); env != nullptr && *env != '\0') return env;
  return PANTO_RENDER_FONT;
}

cv::Size text_size(const std::string& text, int height_px) {
  int baseline = 0;
  cv::Size s = font().getTextSize(text, height_px, -1, &baseline);
  return {s.width, s.height + baseline};
}

void draw_text_boxed(cv::Mat& image_bgr, const std::string& text, cv::Point anchor_px, int height_px,
                     cv::Scalar colour_bgr, HAlign h, VAlign v, cv::Scalar box_bgr) {
  if (text.empty()) return;
  const cv::Size s = text_size(text, height_px);
  int x = anchor_px.x, y = anchor_px.y;
  if (h == HAlign::kCenter) x -= s.width / 2;
  if (h == HAlign::kRight) x -= s.width;
  if (v == VAlign::kMiddle) y -= s.height / 2;
  if (v == VAlign::kBottom) y -= s.height;
  constexpr int kPad = 3;
  cv::rectangle(image_bgr, cv::Rect(x - kPad, y - kPad, s.width + 2 * kPad + 2, s.height + 2 * kPad), box_bgr, -1);
  draw_text(image_bgr, text, anchor_px, height_px, colour_bgr, h, v);
}

void draw_text(cv::Mat& image_bgr, const std::string& text, cv::Point anchor_px, int height_px,
               cv::Scalar colour_bgr, HAlign h, VAlign v, bool rotate_ccw) {
  if (text.empty()) return;
  int baseline = 0;
  const cv::Size glyphs = font().getTextSize(text, height_px, -1, &baseline);
  const cv::Size box{glyphs.width + 2, glyphs.height + baseline + 2};
  if (!rotate_ccw) {
    font().putText(image_bgr, text, aligned_origin(anchor_px, box, baseline, h, v), height_px,
                   colour_bgr, -1, cv::LINE_AA, true);
    return;
  }
  // Draw white-on-black coverage, rotate, then blend the colour in with it as alpha.
  cv::Mat mask(box, CV_8UC3, cv::Scalar::all(0));
  font().putText(mask, text, {1, box.height - 1 - baseline}, height_px, cv::Scalar::all(255), -1,
                 cv::LINE_AA, true);
  cv::rotate(mask, mask, cv::ROTATE_90_COUNTERCLOCKWISE);
  // In the rotated frame, "width" runs upward along the image's y axis.
  int x0 = anchor_px.x, y0 = anchor_px.y;
  if (h == HAlign::kCenter) y0 -= mask.rows / 2;
  if (h == HAlign::kLeft) y0 -= mask.rows;
  if (v == VAlign::kMiddle) x0 -= mask.cols / 2;
  if (v == VAlign::kBottom) x0 -= mask.cols;
  const cv::Rect target = cv::Rect(x0, y0, mask.cols, mask.rows) & cv::Rect({0, 0}, image_bgr.size());
  if (target.empty()) return;
  const cv::Rect source(target.x - x0, target.y - y0, target.width, target.height);
  cv::Mat roi = image_bgr(target);
  cv::Mat m = mask(source);
  for (int r = 0; r < roi.rows; ++r)
    for (int c = 0; c < roi.cols; ++c) {
      const double a = m.at<cv::Vec3b>(r, c)[0] / 255.0;
      if (a <= 0.0) continue;
      cv::Vec3b& px = roi.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<uchar>(px[k] * (1 - a) + colour_bgr[k] * a);
    }
}

}  // namespace panto::render
