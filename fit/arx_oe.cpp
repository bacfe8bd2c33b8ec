#include "fit/arx_oe.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "core/config.h"
#include "core/error.h"
#include "rom/reflection.h"

namespace panto::fit {
namespace {

constexpr int kStride = 8;  // derivatives per pass of the dynamic autodiff

// One window: simulate from `first` (initial outputs measured just before it), count residuals
// from `first + warmup` to `first + warmup + counted`.
struct Window {
  const TrainingRun* run;
  int output;
  Eigen::Index first, warmup, counted;
};

template <class T>
T robust(const T& r, RobustLoss loss, double delta) {
  using std::abs, std::log1p, std::sqrt;
  switch (loss) {
    case RobustLoss::kL2:
      return r;
    case RobustLoss::kHuber: {
      const T a = abs(r);
      if (a <= T(delta)) return r;
      const T psi = sqrt(2.0 * delta * a - delta * delta);
      return r < T(0) ? -psi : psi;
    }
    case RobustLoss::kCauchy: {
      // ψ = r √(ln(1 + x)/x), x = r²/δ²; the ratio's series 1 − x/2 near 0 keeps the jet finite.
      const T x = r * r / (delta * delta);
      if (x < T(1e-8)) return r * (1.0 - 0.25 * x);
      return r * sqrt(log1p(x) / x);
    }
  }
  return r;
}

// θ_param = [ρ_1..ρ_na, b (input by input), c]; a_i = −R^i α_i(tanh ρ), R the largest pole
// radius allowed (OeSettings::max_pole_radius): the poles are R times those of α, inside |z| < R.
struct WindowResidual {
  Window w;
  const rom::ArxOrders* orders;
  bool with_constant;
  RobustLoss loss;
  double delta;
  double radius = 1;

  template <class T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const T* p = parameters[0];
    const int na = orders->na;
    std::vector<T> kappa(static_cast<std::size_t>(na)), a(static_cast<std::size_t>(na));
    for (int i = 0; i < na; ++i) {
      using std::tanh;
      kappa[std::size_t(i)] = tanh(p[i]);
    }
    rom::polynomial_from_reflection(kappa.data(), na, a.data());
    double scale = 1;
    for (auto& v : a) {
      scale *= radius;
      v = -scale * v;
    }
    const T c = with_constant ? p[orders->parameters(true) - 1] : T(0.0);
    const auto& y = w.run->y;
    const auto& u = w.run->u;
    const Eigen::Index n = w.warmup + w.counted;
    std::vector<T> yhat(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index t = w.first + k;
      T v = c;
      for (int i = 1; i <= na; ++i) {
        const Eigen::Index lag = k - i;
        v += a[std::size_t(i - 1)] * (lag >= 0 ? yhat[std::size_t(lag)] : T(y(t - i, w.output)));
      }
      int at = na;
      for (int j = 0; j < orders->inputs(); ++j) {
        const int d = orders->delay[std::size_t(j)];
        for (int l = 0; l < orders->nb[std::size_t(j)]; ++l) v += p[at++] * u(t - d - l, j);
      }
      yhat[std::size_t(k)] = v;
      if (k >= w.warmup) residuals[k - w.warmup] = robust(T(y(t, w.output)) - v, loss, delta);
    }
    return true;
  }
};

Eigen::VectorXd to_internal(const rom::ArxModel& m, bool with_constant, double max_kappa, double radius, bool& clamped) {
  const int na = m.orders().na;
  Eigen::VectorXd theta = m.parameters(with_constant);
  Eigen::VectorXd alpha = -m.a();
  for (int i = 0; i < na; ++i) alpha(i) /= std::pow(radius, i + 1);
  Eigen::VectorXd kappa = rom::reflection_from_polynomial(alpha);
  clamped = false;
  for (int i = 0; i < na; ++i) {
    if (std::abs(kappa(i)) > max_kappa) clamped = true;
    theta(i) = std::atanh(std::clamp(kappa(i), -max_kappa, max_kappa));
  }
  return theta;
}

// The model and ∂θ/∂θ_param (identity except the a-block: through tanh and the step-up).
rom::ArxModel to_model(const rom::ArxOrders& o, const Eigen::VectorXd& internal, bool with_constant, double radius,
                       Eigen::MatrixXd* jacobian) {
  const int na = o.na, P = int(internal.size());
  Eigen::VectorXd kappa(na), alpha(na);
  for (int i = 0; i < na; ++i) kappa(i) = std::tanh(internal(i));
  rom::polynomial_from_reflection(kappa.data(), na, alpha.data());
  Eigen::VectorXd theta = internal, scale(na);
  for (int i = 0; i < na; ++i) scale(i) = std::pow(radius, i + 1);
  theta.head(na) = -scale.cwiseProduct(alpha);
  if (jacobian) {
    *jacobian = Eigen::MatrixXd::Identity(P, P);
    using J1 = ceres::Jet<double, 1>;
    for (int col = 0; col < na; ++col) {
      std::vector<J1> k(static_cast<std::size_t>(na)), a(static_cast<std::size_t>(na));
      for (int i = 0; i < na; ++i) {
        k[std::size_t(i)] = J1(kappa(i));
        if (i == col) k[std::size_t(i)].v(0) = 1.0 - kappa(i) * kappa(i);  // d tanh ρ / dρ
      }
      rom::polynomial_from_reflection(k.data(), na, a.data());
      for (int i = 0; i < na; ++i) (*jacobian)(i, col) = -scale(i) * a[std::size_t(i)].v(0);
    }
  }
  return rom::ArxModel::from_parameters(o, theta, with_constant);
}

std::vector<Window> make_windows(const TrainingSet& set, int output, int n0, int warmup, int length) {
  std::vector<Window> windows;
  for (const auto& run : set.runs()) {
    const Eigen::Index begin = n0 + warmup, end = run.samples();
    if (end - begin < 1) continue;
    Eigen::Index s = begin;
    while (s < end) {
      Eigen::Index n = std::min<Eigen::Index>(length, end - s);
      if (end - (s + n) < length / 2) n = end - s;  // a short tail joins this window
      windows.push_back({&run, output, s - warmup, warmup, n});
      s += n;
    }
  }
  return windows;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + long(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

const char* loss_name(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kL2:
      return "l2";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}

OeResult fit_arx_oe(const TrainingSet& set, int output, const rom::ArxModel& start, bool with_constant,
                    const OeSettings& s) {
  const rom::ArxOrders& orders = start.orders();
  PANTO_CHECK(output >= 0 && output < int(set.outputs().size()), "an output of the set");
  if (orders.inputs() != int(set.inputs().size()))
    throw InputError("fit.start.nb", std::to_string(orders.inputs()) + " inputs",
                     "expected one per input of the training set (" + std::to_string(set.inputs().size()) + ")");
  const double R = s.max_pole_radius;
  if (!(R > 0 && R <= 1)) throw InputError("fit.max_pole_radius", format_value(R), "a radius in (0, 1]");
  OeResult r;
  r.with_constant = with_constant;
  Eigen::VectorXd internal = to_internal(start, with_constant, s.max_start_reflection, R, r.start_clamped);
  const int P = int(internal.size());

  // Warm-up: samples for the start's slowest pole (clamped) to decay to 1 %.
  int warmup = s.warmup_samples;
  if (warmup < 0) {
    double radius = 0;
    const rom::ArxModel clamped = to_model(orders, internal, with_constant, R, nullptr);
    for (Eigen::Index i = 0; i < clamped.poles().size(); ++i) radius = std::max(radius, std::abs(clamped.poles()(i)));
    warmup = radius > 0 ? int(std::min(2000.0, std::ceil(std::log(0.01) / std::log(std::min(radius, 0.9999))))) : 0;
  }
  const int length = s.window_samples > 0 ? s.window_samples : std::max(256, 4 * warmup);
  r.warmup_samples = warmup;
  r.window_samples = length;
  const std::vector<Window> windows = make_windows(set, output, orders.first_free_sample(), warmup, length);
  if (windows.empty())
    throw InputError("fit.window_samples", std::to_string(length),
                     "no run is longer than the lags and the warm-up (" + std::to_string(orders.first_free_sample() + warmup) +
                         " samples)");
  r.windows = int(windows.size());
  for (const auto& w : windows) r.residuals += w.counted;

  auto plain_residuals = [&](const Eigen::VectorXd& theta) {
    std::vector<double> all;
    for (const auto& w : windows) {
      WindowResidual f{w, &orders, with_constant, RobustLoss::kL2, 1.0, R};
      std::vector<double> res(std::size_t(w.counted));
      const double* p[] = {theta.data()};
      f(p, res.data());
      all.insert(all.end(), res.begin(), res.end());
    }
    return all;
  };

  double delta = s.loss_scale;
  if (s.loss != RobustLoss::kL2 && !(delta > 0)) {
    std::vector<double> res = plain_residuals(internal);
    const double med = median(res);
    for (double& v : res) v = std::abs(v - med);
    const double sigma = 1.4826 * median(res);
    delta = (s.loss == RobustLoss::kHuber ? 1.345 : 2.385) * (sigma > 0 ? sigma : 1.0);
  }
  if (s.loss == RobustLoss::kL2) delta = 0;

  ceres::Problem problem;
  std::vector<ceres::CostFunction*> costs;
  for (const auto& w : windows) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<WindowResidual, kStride>(
        new WindowResidual{w, &orders, with_constant, s.loss, delta, R});
    cost->AddParameterBlock(P);
    cost->SetNumResiduals(int(w.counted));
    problem.AddResidualBlock(cost, nullptr, internal.data());
    costs.push_back(cost);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = s.max_iterations;
  options.function_tolerance = s.function_tolerance;
  options.gradient_tolerance = s.gradient_tolerance;
  options.parameter_tolerance = s.parameter_tolerance;
  options.num_threads = s.threads;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  Eigen::MatrixXd G;
  r.model = to_model(orders, internal, with_constant, R, &G);
  r.summary.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.summary.message = summary.message;
  r.summary.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  r.summary.initial_cost = summary.initial_cost;
  r.summary.final_cost = summary.final_cost;
  r.summary.time_s = summary.total_time_in_seconds;
  r.summary.usable = summary.IsSolutionUsable() && r.model.is_stable();
  if (!r.model.is_stable()) r.summary.message += " (the poles reached the unit circle in floating point)";
  r.summary.loss = loss_name(s.loss);
  r.summary.loss_scale = delta;
  {
    const std::vector<double> res = plain_residuals(internal);
    double sum = 0;
    for (double v : res) sum += v * v;
    r.residual_rms = std::sqrt(sum / double(res.size()));
  }

  const auto t0 = std::chrono::steady_clock::now();
  const double dof = double(std::max<Eigen::Index>(1, r.residuals - P));
  const double sigma2 = 2.0 * summary.final_cost / dof;
  if (s.covariance) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = s.threads;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{internal.data(), internal.data()}};
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(P, P);
      cov.GetCovarianceBlock(internal.data(), internal.data(), c.data());
      r.covariance = sigma2 * G * c * G.transpose();
      r.standard_errors = r.covariance.diagonal().cwiseSqrt();
      r.covariance_ok = true;
    }
  }
  if (s.sandwich && windows.size() > 1) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(P, P), meat = Eigen::MatrixXd::Zero(P, P);
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const int m = int(windows[i].counted);
      Eigen::VectorXd res(m);
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(m, P);
      const double* p[] = {internal.data()};
      double* jac[] = {J.data()};
      costs[i]->Evaluate(p, res.data(), jac);
      H.noalias() += J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * res;
      meat.noalias() += g * g.transpose();
    }
    const double groups = double(windows.size());
    const Eigen::MatrixXd Hinv = H.ldlt().solve(Eigen::MatrixXd::Identity(P, P));
    r.sandwich_covariance = groups / (groups - 1) * G * Hinv * meat * Hinv * G.transpose();
    r.sandwich_standard_errors = r.sandwich_covariance.diagonal().cwiseSqrt();
  }
  r.covariance_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace panto::fit
