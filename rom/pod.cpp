#include "rom/pod.h"

#include <cmath>
#include <limits>

#include "core/config.h"
#include "core/error.h"

namespace panto::rom {

Pod::Pod(Eigen::VectorXd mean, Eigen::MatrixXd modes, Eigen::VectorXd energies, Eigen::VectorXd weights,
         double fluctuating_energy)
    : mean_(std::move(mean)),
      energies_(std::move(energies)),
      weights_(std::move(weights)),
      modes_(std::move(modes)),
      fluctuating_energy_(fluctuating_energy) {
  PANTO_CHECK(modes_.rows() == mean_.size() && weights_.size() == mean_.size(), "one mean, weight, mode row per point");
  PANTO_CHECK(energies_.size() == modes_.cols(), "one energy per mode");
}

Pod Pod::compute(const Eigen::MatrixXd& X, const Eigen::VectorXd& area, const std::vector<bool>& excluded,
                 int max_modes) {
  const Eigen::Index n = X.rows(), m = X.cols();
  if (area.size() != n)
    throw InputError("pod.area_m2", std::to_string(area.size()) + " values",
                     "expected one per point (" + std::to_string(n) + ")");
  if (!excluded.empty() && Eigen::Index(excluded.size()) != n)
    throw InputError("pod.excluded", std::to_string(excluded.size()) + " flags",
                     "expected one per point (" + std::to_string(n) + ")");
  if (m < 2) throw InputError("pod.snapshots", std::to_string(m), "expected at least 2 snapshots");
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Index> active;
  for (Eigen::Index p = 0; p < n; ++p) {
    if (!excluded.empty() && excluded[std::size_t(p)]) continue;
    if (!(area(p) >= 0) || !std::isfinite(area(p)))
      throw InputError("pod.area_m2[" + std::to_string(p) + "]", format_value(area(p)), "must be finite and >= 0");
    if (area(p) == 0) continue;
    w(p) = area(p);
    active.push_back(p);
  }
  if (active.empty()) throw InputError("pod.excluded", "every point", "expected at least one point left");

  const Eigen::VectorXd mean = X.rowwise().mean();
  Eigen::MatrixXd A(Eigen::Index(active.size()), m);  // W^{1/2} (X − x̄) on the active points
  for (std::size_t r = 0; r < active.size(); ++r) {
    const Eigen::Index p = active[r];
    A.row(Eigen::Index(r)) = std::sqrt(w(p)) * (X.row(p).array() - mean(p)).matrix();
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU);
  const Eigen::VectorXd s = svd.singularValues();
  const double fluctuating = A.squaredNorm() / double(m);
  // Singular values at round-off level of the largest are not modes (the mean removal alone
  // leaves one of them).
  const double floor = s.size() ? s(0) * double(std::max(A.rows(), m)) * std::numeric_limits<double>::epsilon() : 0;
  int r = 0;
  while (r < s.size() && s(r) > floor) ++r;
  if (max_modes >= 0) r = std::min(r, max_modes);

  Eigen::MatrixXd modes = Eigen::MatrixXd::Zero(n, r);
  Eigen::VectorXd energies(r);
  for (int i = 0; i < r; ++i) {
    energies(i) = s(i) * s(i) / double(m);
    for (std::size_t k = 0; k < active.size(); ++k) {
      const Eigen::Index p = active[k];
      modes(p, i) = svd.matrixU()(Eigen::Index(k), i) / std::sqrt(w(p));
    }
    Eigen::Index at = 0;
    modes.col(i).cwiseAbs().maxCoeff(&at);
    if (modes(at, i) < 0) modes.col(i) *= -1.0;
  }
  Eigen::VectorXd masked_mean = mean;
  for (Eigen::Index p = 0; p < n; ++p)
    if (w(p) == 0) masked_mean(p) = 0;
  return Pod(masked_mean, modes, energies, w, fluctuating);
}

Eigen::VectorXd Pod::cumulative_energy_fraction() const {
  Eigen::VectorXd c(energies_.size());
  double sum = 0;
  for (Eigen::Index i = 0; i < energies_.size(); ++i) c(i) = (sum += energies_(i)) / fluctuating_energy_;
  return c;
}

int Pod::modes_for_energy_fraction(double fraction) const {
  const Eigen::VectorXd c = cumulative_energy_fraction();
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (c(i) >= fraction) return int(i + 1);
  return -1;
}

Eigen::VectorXd Pod::project(const Eigen::VectorXd& field, int r) const {
  PANTO_CHECK(field.size() == points(), "a field on the POD's points");
  if (r < 0) r = modes_kept();
  PANTO_CHECK(r <= modes_kept(), "no more modes than kept");
  const Eigen::VectorXd weighted = weights_.cwiseProduct(field - mean_);
  return modes_.leftCols(r).transpose() * weighted;
}

Eigen::VectorXd Pod::reconstruct(const Eigen::VectorXd& a) const {
  PANTO_CHECK(a.size() <= modes_kept(), "no more coefficients than modes");
  return mean_ + modes_.leftCols(a.size()) * a;
}

}  // namespace panto::rom
