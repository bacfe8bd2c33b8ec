#include "render/run_products.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/json.h"
#include "synthetic_run.h"

namespace panto::render {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_render_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

void expect_images(const std::vector<fs::path>& images) {
  for (const fs::path& p : images) {
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
    const cv::Mat img = cv::imread(p.string());
    ASSERT_FALSE(img.empty()) << p;
    EXPECT_GE(img.cols, 800);
  }
}

TEST(RunProducts, PcsRunImagesAndSelfContainedReport) {
  const fs::path run = fresh_dir("pcs_run");
  test::write_pcs_run(run);
  const auto images = render_run(run);
  ASSERT_GE(images.size(), 6u);
  expect_images(images);
  for (const char* name : {"contact_force.png", "displacements.png", "contact_force_psd.png", "contact_point_psd.png"})
    EXPECT_TRUE(fs::is_regular_file(run / "images" / name)) << name;

  // The 350 N line is drawn red across the contact-force plot.
  const cv::Mat cf = cv::imread((run / "images" / "contact_force.png").string());
  int red = 0;
  for (int r = 0; r < cf.rows; ++r)
    for (int c = 0; c < cf.cols; ++c) {
      const cv::Vec3b p = cf.at<cv::Vec3b>(r, c);
      red += p[2] > 180 && p[1] < 90 && p[0] < 90;
    }
  EXPECT_GT(red, 500);

  const fs::path report = write_report(run);
  EXPECT_EQ(report, run / "report.html");
  const std::string html = slurp(report);
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,"), images.size());
  EXPECT_EQ(count(html, "src=\"") , images.size());  // nothing linked from outside the file
  EXPECT_NE(html.find("synthetic_300kmh"), std::string::npos);
  EXPECT_NE(html.find("EN 50367"), std::string::npos);
  EXPECT_NE(html.find(">PASS<"), std::string::npos);
  EXPECT_NE(html.find("paper_sim"), std::string::npos);
  // case.resolved.toml shown, escaped.
  EXPECT_NE(html.find("speed_kmh = 300.0"), std::string::npos);
  EXPECT_NE(html.find("&lt;Table 1&gt; &amp; &quot;paper&quot;"), std::string::npos);
  fs::remove_all(run);
}

TEST(RunProducts, OneParameterSweep) {
  const fs::path run = fresh_dir("sweep1");
  test::write_sweep_run(run, 1);
  const auto images = render_run(run);
  expect_images(images);
  EXPECT_TRUE(fs::is_regular_file(run / "images" / "sweep_contact_force_std_N.png"));
  EXPECT_TRUE(fs::is_regular_file(run / "images" / "sweep_en50367.png"));  // the combined chart with the limits
  EXPECT_TRUE(fs::is_regular_file(run / "images" / "optimum_contact_force.png"));
  const std::string html = slurp(write_report(run));
  EXPECT_EQ(count(html, "data:image/png;base64,"), images.size());
  EXPECT_NE(html.find("pan head mass (kg) = 6"), std::string::npos);  // optimum at the centre
  EXPECT_NE(html.find("class=\"highlight\""), std::string::npos);
  fs::remove_all(run);
}

// The optimum is the sweep's, named only when the case asked for one ([sweep] optimum): the
// renderer no longer picks one of its own.
TEST(RunProducts, ASweepThatAskedForNoOptimumShowsNone) {
  const fs::path run = fresh_dir("sweep_no_optimum");
  test::write_sweep_run(run, 1, false);
  render_run(run);
  EXPECT_FALSE(fs::exists(run / "images" / "optimum_contact_force.png"));
  const std::string html = slurp(write_report(run));
  EXPECT_EQ(html.find("Optimum"), std::string::npos);
  EXPECT_EQ(html.find("class=\"highlight\""), std::string::npos);
  fs::remove_all(run);
}

TEST(RunProducts, ASweepWithoutPassingPointsNamesNoOptimum) {
  const fs::path run = fresh_dir("sweep_none_pass");
  test::write_sweep_run(run, 1);
  Json s = read_json(run / "summary.json");
  s["optimum"]["point"] = nullptr;  // what the sweep writes when no point passes
  std::ofstream(run / "summary.json") << s.dump(2);
  render_run(run);
  EXPECT_FALSE(fs::exists(run / "images" / "optimum_contact_force.png"));
  const std::string html = slurp(write_report(run));
  EXPECT_NE(html.find("No point passes EN 50367: no optimum"), std::string::npos);
  fs::remove_all(run);
}

TEST(RunProducts, TwoParameterSweepGivesHeatMaps) {
  const fs::path run = fresh_dir("sweep2");
  test::write_sweep_run(run, 2);
  const auto images = render_run(run);
  expect_images(images);
  const cv::Mat map = cv::imread((run / "images" / "sweep_contact_force_std_N.png").string());
  EXPECT_EQ(map.cols, 1200);
  const std::string html = slurp(write_report(run));
  EXPECT_NE(html.find("pan head stiffness (N/m) = 7500"), std::string::npos);
  fs::remove_all(run);
}

// A hifi run: field images from the last VTS snapshot (the cylinder found as the O-grid's
// wall and drawn grey), force and coefficient histories, lift spectrum.
TEST(RunProducts, HifiRunFieldsAndForces) {
  const fs::path run = fresh_dir("hifi");
  test::write_hifi_run(run);
  const auto images = render_run(run);
  expect_images(images);
  for (const char* name : {"field_velocity.png", "field_vorticity.png", "field_pressure.png", "forces.png",
                           "force_coefficients.png", "lift_psd.png"})
    EXPECT_TRUE(fs::is_regular_file(run / "images" / name)) << name;
  // The view spans 4 body sizes upstream and across and 12 downstream; the body is grey.
  const cv::Mat v = cv::imread((run / "images" / "field_velocity.png").string());
  int grey = 0;
  for (int r = 0; r < v.rows; ++r)
    for (int c = 0; c < v.cols; ++c) {
      const cv::Vec3b p = v.at<cv::Vec3b>(r, c);
      grey += p[0] == 150 && p[1] == 150 && p[2] == 150;
    }
  EXPECT_GT(grey, 1000);  // a 0.1 m disc at ≈ 850 px / 1.6 m ≈ 53 px across
  const std::string html = slurp(write_report(run));
  EXPECT_EQ(count(html, "data:image/png;base64,"), images.size());
  EXPECT_NE(html.find("body.strouhal"), std::string::npos);
  fs::remove_all(run);
}

TEST(RunProducts, BadRunDirectoriesAreNamed) {
  const fs::path missing = fresh_dir("missing");
  try {
    render_run(missing);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_report(missing), std::runtime_error);

  const fs::path bad = fresh_dir("bad_json");
  fs::create_directories(bad);
  std::ofstream(bad / "summary.json") << "{ \"kind\": ";
  try {
    render_run(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
  std::ofstream(bad / "summary.json") << "{ \"kind\": \"warp\" }";
  try {
    render_run(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("\"warp\""), std::string::npos) << e.what();
  }
  std::ofstream(bad / "summary.json") << "{ \"kind\": \"pcs\" }";
  try {
    render_run(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pcs.csv"), std::string::npos) << e.what();
  }
  fs::remove_all(bad);
}

}  // namespace
}  // namespace panto::render
