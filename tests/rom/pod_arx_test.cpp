#include "rom/pod_arx.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/vtk.h"
#include "tests/rom/test_models.h"

namespace panto::rom {
namespace {

namespace fs = std::filesystem;

// Inputs of the test model (physical units), a few steps of each.
Eigen::MatrixXd inputs(Eigen::Index n) {
  Eigen::MatrixXd u(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) u.row(k) << 0.004 * std::sin(0.3 * double(k)), 0.05 * std::cos(0.2 * double(k));
  return u;
}

// Each coefficient is its model's free run in model units, mapped back with its mean and scale:
// the same recursion as ArxModel::simulate from the same start.
TEST(PodArx, CoefficientsAreEachModelsFreeRunInPhysicalUnits) {
  const SurrogateModel m = testing::pod_arx_model();
  const PodField& f = m.pod[0];
  const Eigen::MatrixXd u = inputs(40);
  Eigen::MatrixXd un = u;
  for (int j = 0; j < 2; ++j) un.col(j) = (u.col(j).array() - m.inputs[std::size_t(j)].offset) / m.inputs[std::size_t(j)].scale;
  Eigen::MatrixXd measured(3, 2);
  measured << 0.1, -0.2, 0.15, -0.1, 0.05, 0.0;
  const Eigen::MatrixXd a = simulate_pod_coefficients(m, f, u, measured);
  ASSERT_EQ(a.rows(), 40);
  ASSERT_EQ(a.cols(), 2);
  for (int i = 0; i < 2; ++i) {
    const OutputModel& c = f.arx.coefficients[std::size_t(i)];
    const int n0 = c.model.orders().first_free_sample();  // 2: the delayed second input
    ASSERT_EQ(n0, 2);
    const Eigen::VectorXd y = c.model.simulate(un, (measured.col(i).head(n0).array() - c.mean) / c.scale);
    for (int k = 0; k < n0; ++k) EXPECT_EQ(a(k, i), measured(k, i));
    for (int k = n0; k < 40; ++k) EXPECT_NEAR(a(k, i), c.mean + c.scale * y(k), 1e-15) << k;
  }
  // from rest: a constant input gives each coefficient its steady state from the first sample
  const Eigen::MatrixXd still = Eigen::MatrixXd::Constant(5, 2, 0.002);
  const Eigen::MatrixXd r = simulate_pod_coefficients(m, f, still);
  for (int i = 0; i < 2; ++i) {
    const OutputModel& c = f.arx.coefficients[std::size_t(i)];
    const Eigen::Vector2d un0(0.002 / m.inputs[0].scale, 0.002 / m.inputs[1].scale);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(r(k, i), c.mean + c.scale * c.model.steady_state_output(un0), 1e-14);
  }
  // a noise realisation adds each coefficient's AR process (seed + i) after the measured start
  const Eigen::MatrixXd noisy = simulate_pod_coefficients(m, f, u, measured, 7);
  for (int i = 0; i < 2; ++i) {
    const OutputModel& c = f.arx.coefficients[std::size_t(i)];
    const Eigen::VectorXd e = c.noise.simulate(38, 7 + std::uint64_t(i));
    for (int k = 2; k < 40; ++k) EXPECT_NEAR(noisy(k, i), a(k, i) + c.scale * e(k - 2), 1e-14);
  }
  EXPECT_THROW(simulate_pod_coefficients(m, f, u.leftCols(1)), InputError);
  EXPECT_THROW(simulate_pod_coefficients(m, f, u, measured.topRows(1)), InputError);
  PodField plain = f;
  plain.arx = {};
  EXPECT_THROW(simulate_pod_coefficients(m, plain, u), InputError);
}

TEST(PodArx, ReconstructionIsTheMeanPlusTheModes) {
  const SurrogateModel m = testing::pod_arx_model();
  const PodField& f = m.pod[0];
  Eigen::MatrixXd a(3, 2);
  a << 1.0, 0.0, 0.0, -2.0, 0.5, 0.25;
  const Eigen::MatrixXd x = reconstruct_fields(f, a);
  ASSERT_EQ(x.rows(), 50);
  ASSERT_EQ(x.cols(), 3);
  for (int k = 0; k < 3; ++k)
    for (int p = 0; p < 50; ++p)
      EXPECT_NEAR(x(p, k), f.pod.mean()(p) + a(k, 0) * f.pod.modes()(p, 0) + a(k, 1) * f.pod.modes()(p, 1), 1e-15);
  EXPECT_EQ(x(3, 1), 0.0);  // excluded
  EXPECT_EQ(reconstruct_fields(f, a.leftCols(1)).col(2), f.pod.mean() + 0.5 * f.pod.modes().col(0));
}

// The frame has the sampled frames' layout: one float32 array per component, the mask, the
// window whose cell centres are the raster's points.
TEST(PodArx, WritesAFrameInTheSampledFrameLayout) {
  const SurrogateModel m = testing::pod_arx_model();
  const PodField& f = m.pod[0];
  const fs::path dir = fs::temp_directory_path() / "panto_pod_arx_frames";
  fs::remove_all(dir);
  Eigen::MatrixXd a(2, 2);
  a << 0.3, -0.1, -0.2, 0.4;
  const Eigen::MatrixXd x = reconstruct_fields(f, a);
  EXPECT_EQ(write_pod_frames(dir, f, x, 0.01), 2);
  EXPECT_TRUE(fs::exists(dir / "pod.pvd"));
  const VtiImage img = read_vti(dir / "pod_00000001.vti");
  EXPECT_EQ(img.nx, 5);
  EXPECT_EQ(img.ny, 5);
  EXPECT_EQ(img.origin_m, f.raster.origin_m);
  EXPECT_EQ(img.spacing_m, f.raster.spacing_m);
  ASSERT_NE(img.meta("TimeValue"), nullptr);
  EXPECT_NEAR(img.meta("TimeValue")->values[0], 0.01 + 4e-4, 1e-15);
  ASSERT_NE(img.meta("window_m"), nullptr);
  EXPECT_EQ(img.meta("window_m")->values, (std::vector<double>{-1.0, 1.5, 0.0, 2.5}));
  const VtiField *u = img.field("u_mps"), *v = img.field("v_mps"), *mask = img.field("mask");
  ASSERT_TRUE(u && v && mask);
  for (int p = 0; p < 25; ++p) {
    EXPECT_EQ(mask->values[std::size_t(p)], p == 3 ? 1.0 : 0.0) << p;
    EXPECT_EQ(u->values[std::size_t(p)], double(float(x(p, 1)))) << p;
    EXPECT_EQ(v->values[std::size_t(p)], double(float(x(25 + p, 1)))) << p;
  }
  EXPECT_EQ(u->values[3], 0.0);
  EXPECT_THROW(write_pod_frame(dir / "bad.vti", f, x.col(0).head(25), 0.0), InputError);
  PodField no_raster = f;
  no_raster.raster = {};
  EXPECT_THROW(write_pod_frame(dir / "bad.vti", no_raster, x.col(0), 0.0), InputError);
}

}  // namespace
}  // namespace panto::rom
