#include "rom/pod.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"

namespace panto::rom {
namespace {

constexpr double kPi = std::numbers::pi;

// A stretched 40 × 30 grid on [0, 2] × [0, 1] (cell areas vary by ~3×), with a disc of points
// inside a "body" excluded. Five separable fields, made w-orthonormal on the active points
// by Gram–Schmidt, are the true modes; their coefficients are cosines at distinct whole
// frequencies over 64 snapshots, so (1/m) Σ_j a_i a_k = λ_i δ_ik and Σ_j a_i = 0 exactly. The
// POD must return these modes and energies to round-off.
struct Field {
  int nx = 40, ny = 30, m = 64;
  Eigen::VectorXd x, y, area;
  std::vector<bool> excluded;
  Eigen::MatrixXd modes;                 // true modes, points × 5
  std::vector<double> energy = {6.0, 2.5, 1.0, 0.45, 0.05};  // cumulative 60, 85, 95, 99.5, 100 %
  std::vector<int> frequency = {1, 3, 4, 7, 10};
  Eigen::MatrixXd snapshots;
  Eigen::VectorXd mean;

  Field() {
    const int n = nx * ny;
    x.resize(n);
    y.resize(n);
    area.resize(n);
    excluded.assign(std::size_t(n), false);
    auto edge = [](int i, int cells, double length) { return length * std::pow(double(i) / cells, 1.3); };
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int p = j * nx + i;
        const double x0 = edge(i, nx, 2.0), x1 = edge(i + 1, nx, 2.0);
        x(p) = 0.5 * (x0 + x1);
        y(p) = (j + 0.5) / ny;
        area(p) = (x1 - x0) / ny;
        excluded[std::size_t(p)] = std::hypot(x(p) - 0.7, y(p) - 0.5) < 0.2;
      }
    Eigen::MatrixXd g(n, 5);
    for (int p = 0; p < n; ++p) {
      g(p, 0) = std::sin(kPi * x(p) / 2) * std::sin(kPi * y(p));
      g(p, 1) = std::sin(kPi * x(p)) * std::sin(kPi * y(p));
      g(p, 2) = std::cos(kPi * x(p) / 2) * std::sin(2 * kPi * y(p));
      g(p, 3) = x(p) * y(p);
      g(p, 4) = std::sin(3 * kPi * x(p) / 2) * std::cos(kPi * y(p));
    }
    Eigen::VectorXd w = area;
    for (int p = 0; p < n; ++p)
      if (excluded[std::size_t(p)]) w(p) = 0;
    modes = Eigen::MatrixXd::Zero(n, 5);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd v = g.col(k);
      for (int i = 0; i < k; ++i) v -= modes.col(i).dot(w.cwiseProduct(v)) * modes.col(i);
      for (int p = 0; p < n; ++p)
        if (excluded[std::size_t(p)]) v(p) = 0;
      modes.col(k) = v / std::sqrt(v.dot(w.cwiseProduct(v)));
    }
    mean = (3.0 + x.array() - y.array()).matrix();
    snapshots.resize(n, m);
    for (int s = 0; s < m; ++s) {
      Eigen::VectorXd f = mean;
      for (int k = 0; k < 5; ++k) f += coefficient(k, s) * modes.col(k);
      for (int p = 0; p < n; ++p)
        if (excluded[std::size_t(p)]) f(p) = 1e3 * std::sin(double(s * p));  // must not matter
      snapshots.col(s) = f;
    }
  }
  double coefficient(int k, int s) const {
    return std::sqrt(2 * energy[std::size_t(k)]) * std::cos(2 * kPi * frequency[std::size_t(k)] * s / m);
  }
};

TEST(Pod, RecoversModesAndEnergiesOfASeparableFieldSet) {
  const Field f;
  const Pod pod = Pod::compute(f.snapshots, f.area, f.excluded);
  ASSERT_EQ(pod.modes_kept(), 5);  // the rest are round-off
  EXPECT_NEAR(pod.fluctuating_energy(), 10.0, 1e-11);
  Eigen::VectorXd w = pod.weights();
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(pod.energies()(k), f.energy[std::size_t(k)], 1e-11) << k;
    EXPECT_NEAR(std::abs(pod.modes().col(k).dot(w.cwiseProduct(f.modes.col(k)))), 1.0, 1e-10) << k;
  }
  for (Eigen::Index p = 0; p < pod.points(); ++p)
    if (f.excluded[std::size_t(p)]) {
      EXPECT_EQ(pod.modes().row(p).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ(w(p), 0.0);
    }
  EXPECT_EQ(pod.modes_for_energy_fraction(0.90), 3);
  EXPECT_EQ(pod.modes_for_energy_fraction(0.99), 4);
  EXPECT_EQ(pod.modes_for_energy_fraction(1.5), -1);
}

TEST(Pod, ProjectionGivesTheCoefficientsAndReconstructionTheSnapshot) {
  const Field f;
  const Pod pod = Pod::compute(f.snapshots, f.area, f.excluded);
  for (int s : {0, 5, 17, 63}) {
    const Eigen::VectorXd a = pod.project(f.snapshots.col(s));
    for (int k = 0; k < 5; ++k) {
      const double sign = pod.modes().col(k).dot(pod.weights().cwiseProduct(f.modes.col(k))) > 0 ? 1 : -1;
      EXPECT_NEAR(a(k), sign * f.coefficient(k, s), 1e-10) << s << " " << k;
    }
    const Eigen::VectorXd back = pod.reconstruct(a);
    for (Eigen::Index p = 0; p < pod.points(); ++p)
      if (!f.excluded[std::size_t(p)]) {
        ASSERT_NEAR(back(p), f.snapshots(p, s), 1e-10) << p;
      }
    // Three modes hold 95 % of the energy: the rest of the snapshot's fluctuation is the error.
    const Eigen::VectorXd three = pod.reconstruct(a.head(3));
    const Eigen::VectorXd err = (three - f.snapshots.col(s)).cwiseProduct(pod.weights().cwiseSqrt());
    double expected = 0;
    for (int k = 3; k < 5; ++k) expected += f.coefficient(k, s) * f.coefficient(k, s);
    EXPECT_NEAR(err.squaredNorm(), expected, 1e-10);
  }
  const Pod two = Pod::compute(f.snapshots, f.area, f.excluded, 2);
  EXPECT_EQ(two.modes_kept(), 2);
  EXPECT_NEAR(two.fluctuating_energy(), 10.0, 1e-11);  // the dropped modes still count
}

TEST(Pod, BadInputNamesTheField) {
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(4, 3);
  EXPECT_THROW(Pod::compute(X, Eigen::VectorXd::Ones(3)), InputError);
  EXPECT_THROW(Pod::compute(X.leftCols(1), Eigen::VectorXd::Ones(4)), InputError);
  EXPECT_THROW(Pod::compute(X, Eigen::Vector4d(1, -1, 1, 1)), InputError);
  EXPECT_THROW(Pod::compute(X, Eigen::VectorXd::Ones(4), std::vector<bool>(4, true)), InputError);
}

}  // namespace
}  // namespace panto::rom
