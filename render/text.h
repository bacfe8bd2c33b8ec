// Text on images with FreeType (cv::freetype, DejaVu Sans): anti-aliased, any size, with
// alignment and 90° rotation for vertical axis labels.
#pragma once

#include <opencv2/core.hpp>

#include <string>

namespace panto::render {

enum class HAlign { kLeft, kCenter, kRight };
enum class VAlign { kTop, kMiddle, kBottom };

/// Draws `text` (UTF-8) with its anchor at `anchor_px`; `height_px` is the font's pixel
/// height. `rotate_ccw` turns it 90° counter-clockwise about the anchor (y-axis labels).
void draw_text(cv::Mat& image_bgr, const std::string& text, cv::Point anchor_px, int height_px,
               cv::Scalar colour_bgr = {0, 0, 0}, HAlign h = HAlign::kLeft,
               VAlign v = VAlign::kBottom, bool rotate_ccw = false);

/// draw_text on a filled box (a few pixels larger than the text), so that labels placed
/// over data stay legible.
void draw_text_boxed(cv::Mat& image_bgr, const std::string& text, cv::Point anchor_px, int height_px,
                     cv::Scalar colour_bgr, HAlign h, VAlign v, cv::Scalar box_bgr = {255, 255, 255});

/// Width and height in pixels that draw_text would cover (unrotated).
cv::Size text_size(const std::string& text, int height_px);

/// The font file used (PANTO_RENDER_FONT at build time, overridable with the environment
/// variable PANTO_FONT). Throws std::runtime_error if it cannot be loaded.
std::string font_path();

}  // namespace panto::render
