#include "render/image.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace panto::render {
namespace {

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(base64_encode(bytes("")), "");
  EXPECT_EQ(base64_encode(bytes("f")), "Zg==");
  EXPECT_EQ(base64_encode(bytes("fo")), "Zm8=");
  EXPECT_EQ(base64_encode(bytes("foo")), "Zm9v");
  EXPECT_EQ(base64_encode(bytes("foobar")), "Zm9vYmFy");
}

TEST(Png, WriteReadRoundTripAndErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "panto_render_image_test";
  cv::Mat img(20, 30, CV_8UC3, cv::Scalar(10, 20, 30));
  write_png(dir / "sub" / "a.png", img);
  const cv::Mat back = cv::imread((dir / "sub" / "a.png").string());
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(back.at<cv::Vec3b>(5, 5), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(png_data_uri(dir / "sub" / "a.png").rfind("data:image/png;base64,iVBOR", 0), 0u);
  EXPECT_THROW(write_png(dir / "empty.png", cv::Mat()), IoError);
  EXPECT_THROW(png_data_uri(dir / "missing.png"), IoError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace panto::render
