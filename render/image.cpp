#include "render/image.h"

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iterator>

#include "core/error.h"

namespace panto::render {

void write_png(const std::filesystem::path& path, const cv::Mat& image_bgr) {
  if (image_bgr.empty()) throw IoError("cannot write empty image to " + path.string());
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image_bgr, {cv::IMWRITE_PNG_COMPRESSION, 3});
  } catch (const cv::Exception& e) {
    throw IoError("cannot write PNG " + path.string() + ": " + e.what());
  }
  if (!ok) throw IoError("cannot write PNG " + path.string());
}

std::vector<std::uint8_t> encode_png(const cv::Mat& image_bgr) {
  std::vector<std::uint8_t> bytes;
  if (image_bgr.empty() || !cv::imencode(".png", image_bgr, bytes))
    throw std::runtime_error("PNG encoding failed");
  return bytes;
}

std::string base64_encode(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t(bytes[i]) << 16) | (std::uint32_t(bytes[i + 1]) << 8) |
                            bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint32_t(bytes[i]) << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = (std::uint32_t(bytes[i]) << 16) | (std::uint32_t(bytes[i + 1]) << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string png_data_uri(const std::filesystem::path& png_path) {
  std::ifstream in(png_path, std::ios::binary);
  if (!in) throw IoError("cannot read image " + png_path.string());
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  return "data:image/png;base64," + base64_encode(bytes);
}

}  // namespace panto::render
