// Image output: PNG files through OpenCV and in-memory PNG for embedding in HTML.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace panto::render {

/// Writes an 8-bit BGR (or grey) image as PNG, creating the parent folder. Throws
/// panto::IoError naming the path when it cannot be written or the image is empty.
void write_png(const std::filesystem::path& path, const cv::Mat& image_bgr);

/// PNG bytes of an image (throws std::runtime_error if encoding fails).
std::vector<std::uint8_t> encode_png(const cv::Mat& image_bgr);

/// RFC 4648 base64 (with padding) of raw bytes.
std::string base64_encode(const std::vector<std::uint8_t>& bytes);

/// "data:image/png;base64,..." for a PNG file's bytes; throws panto::IoError if unreadable.
std::string png_data_uri(const std::filesystem::path& png_path);

}  // namespace panto::render
