#include "render/scene3d.h"

#include <gtest/gtest.h>

#include "render/marching_cubes.h"

namespace panto::render {
namespace {

TriangleMesh sphere(double radius_m) {
  UniformGrid3D g = make_uniform_grid({-1, -1, -1}, {1, 1, 1}, 41, 41, 41);
  Field3D f{"r2_m2", {}};
  for (int k = 0; k < 41; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i) f.values.push_back(float(g.position_m(i, j, k).squaredNorm()));
  g.set_field(f);
  return marching_cubes(g, "r2_m2", radius_m * radius_m);
}

// A red sphere seen head-on: red in the middle, white background in the corners, darker
// towards the silhouette (diffuse ∝ cos of the angle to the head light), and anti-aliased
// edge pixels that mix red with white.
TEST(Scene3D, LitSphereIsShadedAndAntiAliased) {
  auto ctx = make_gl_context();
  const TriangleMesh mesh = sphere(0.5);
  Scene3DOptions o;
  o.width_px = 400;
  o.height_px = 400;
  o.camera.eye_m = {0, 0, 4};
  o.camera.target_m = {0, 0, 0};
  o.camera.fov_y_deg = 30;
  const cv::Mat img = render_scene3d(*ctx, {{&mesh, cv::Scalar(0, 0, 220)}}, o);
  const cv::Vec3b centre = img.at<cv::Vec3b>(200, 200);
  EXPECT_GT(centre[2], 170);
  EXPECT_LT(centre[1], 90);
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));
  // Sphere radius on screen: 0.5 / (4 tan 15°) of the half height ≈ 93 px.
  const int rim = 200 + 85;
  EXPECT_LT(img.at<cv::Vec3b>(200, rim)[2], centre[2]);
  // Sphere pixels have G ≤ 0.22·255 (specular only), background 255: pixels in between are
  // edge pixels blended by multisampling, about one per pixel of the ~2π·93 px outline.
  int mixed = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const int g = img.at<cv::Vec3b>(r, c)[1];
      mixed += g > 90 && g < 220;
    }
  EXPECT_GT(mixed, 150);
  EXPECT_LT(mixed, 1500);
}

TEST(Scene3D, ColourMappedMeshAndTubes) {
  auto ctx = make_gl_context();
  TriangleMesh mesh = sphere(0.4);
  for (std::size_t k = 0; k < mesh.scalars.size(); ++k) mesh.scalars[k] = mesh.positions_m[k].y();
  Polyline3D line;
  for (int k = 0; k <= 20; ++k) line.points_m.push_back({-0.9 + 0.09 * k, 0.6, 0.0});
  const TriangleMesh tubes = make_tubes({line}, 0.03, 8);
  EXPECT_EQ(tubes.triangles(), 20u * 8u * 2u);
  Scene3DOptions o;
  o.width_px = 640;
  o.height_px = 400;
  o.camera = fit_camera({-1, -1, -1}, {1, 1, 1}, 0.0, 0.0);
  o.colour_label = "y (m)";
  o.title = "sphere";
  Polyline3D thin;
  thin.points_m = {{-0.9, -0.7, 0.0}, {0.9, -0.7, 0.0}};
  o.lines = {thin};
  const cv::Mat img = render_scene3d(*ctx, {{&mesh, {}}, {&tubes, cv::Scalar(40, 40, 40)}}, o);
  ASSERT_EQ(img.size(), cv::Size(640, 400));
  // Top of the sphere takes the high end of viridis (yellow), the bottom the low end (purple).
  int yellow = 0, purple = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols - 200; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      if (p[2] > p[0] + 40 && p[1] > p[0] + 40) yellow += r < img.rows / 2;  // R, G ≫ B
      if (p[0] > p[1] + 20 && p[2] > p[1]) purple += r > img.rows / 2;         // B, R > G
    }
  EXPECT_GT(yellow, 50);
  EXPECT_GT(purple, 50);
  // The thin line below the sphere: grey-to-black pixels in the lower half.
  int dark_line = 0;
  for (int r = img.rows / 2; r < img.rows; ++r)
    for (int c = 0; c < img.cols - 200; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      dark_line += p[0] < 120 && p[1] < 120 && p[2] < 120 && std::abs(int(p[0]) - int(p[2])) < 20;
    }
  EXPECT_GT(dark_line, 100);  // projected length ≈ 190 px, 1 px wide, blended at its edges
}

}  // namespace
}  // namespace panto::render
