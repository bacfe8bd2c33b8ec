#include "rom/arx_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace panto::rom {

int ArxOrders::b_count() const {
  int n = 0;
  for (int v : nb) n += v;
  return n;
}

int ArxOrders::max_input_lag() const {
  int lag = -1;
  for (std::size_t j = 0; j < nb.size(); ++j)
    if (nb[j] > 0) lag = std::max(lag, delay[j] + nb[j] - 1);
  return lag;
}

int ArxOrders::first_free_sample() const { return std::max(na, max_input_lag()); }

void ArxOrders::check(const std::string& field) const {
  if (na < 0) throw InputError(field + ".na", std::to_string(na), "must be >= 0");
  if (delay.size() != nb.size())
    throw InputError(field + ".delay", std::to_string(delay.size()) + " values",
                     "expected one per input (" + std::to_string(nb.size()) + ")");
  for (std::size_t j = 0; j < nb.size(); ++j) {
    if (nb[j] < 0) throw InputError(field + ".nb[" + std::to_string(j) + "]", std::to_string(nb[j]), "must be >= 0");
    if (delay[j] < 0)
      throw InputError(field + ".delay[" + std::to_string(j) + "]", std::to_string(delay[j]), "must be >= 0");
  }
}

ArxModel::ArxModel(ArxOrders orders, Eigen::VectorXd a, std::vector<Eigen::VectorXd> b, double c)
    : orders_(std::move(orders)), a_(std::move(a)), b_(std::move(b)), c_(c) {
  orders_.check("arx");
  PANTO_CHECK(a_.size() == orders_.na, "one a coefficient per pole");
  PANTO_CHECK(int(b_.size()) == orders_.inputs(), "one b vector per input");
  for (int j = 0; j < orders_.inputs(); ++j)
    PANTO_CHECK(b_[std::size_t(j)].size() == orders_.nb[std::size_t(j)], "nb_j taps of input j");
}

ArxModel ArxModel::from_parameters(const ArxOrders& orders, const Eigen::VectorXd& theta, bool with_constant) {
  PANTO_CHECK(theta.size() == orders.parameters(with_constant), "θ has the size of the orders");
  Eigen::VectorXd a = theta.head(orders.na);
  std::vector<Eigen::VectorXd> b;
  int at = orders.na;
  for (int nb : orders.nb) {
    b.push_back(theta.segment(at, nb));
    at += nb;
  }
  return ArxModel(orders, a, b, with_constant ? theta(at) : 0.0);
}

Eigen::VectorXd ArxModel::parameters(bool with_constant) const {
  Eigen::VectorXd theta(orders_.parameters(with_constant));
  theta.head(orders_.na) = a_;
  int at = orders_.na;
  for (const auto& bj : b_) {
    theta.segment(at, bj.size()) = bj;
    at += int(bj.size());
  }
  if (with_constant) theta(at) = c_;
  return theta;
}

std::vector<std::string> ArxModel::parameter_names(bool with_constant) const {
  std::vector<std::string> names;
  // appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "b" + to_string(j) + …
  for (int i = 1; i <= orders_.na; ++i) names.push_back(std::string("a").append(std::to_string(i)));
  for (int j = 0; j < orders_.inputs(); ++j)
    for (int l = 0; l < orders_.nb[std::size_t(j)]; ++l)
      names.push_back(std::string("b").append(std::to_string(j)).append("_").append(std::to_string(l)));
  if (with_constant) names.push_back("c");
  return names;
}

ArxModel::State ArxModel::rest_state(const Eigen::VectorXd& u) const {
  PANTO_CHECK(u.size() == inputs(), "one value per input");
  State s;
  s.y_past = Eigen::VectorXd::Constant(orders_.na, steady_state_output(u));
  for (int j = 0; j < inputs(); ++j) {
    const int n = orders_.nb[std::size_t(j)] > 0 ? orders_.delay[std::size_t(j)] + orders_.nb[std::size_t(j)] : 0;
    s.u_past.push_back(Eigen::VectorXd::Constant(n, u(j)));
  }
  return s;
}

namespace {
void shift_in(Eigen::VectorXd& past, double newest) {
  const Eigen::Index n = past.size();
  if (n == 0) return;
  for (Eigen::Index i = n - 1; i > 0; --i) past(i) = past(i - 1);
  past(0) = newest;
}
}  // namespace

void ArxModel::push(State& s, const Eigen::VectorXd& u_k, double y_k) const {
  for (int j = 0; j < inputs(); ++j) shift_in(s.u_past[std::size_t(j)], u_k(j));
  shift_in(s.y_past, y_k);
}

double ArxModel::step(State& s, const Eigen::VectorXd& u_k) const {
  for (int j = 0; j < inputs(); ++j) shift_in(s.u_past[std::size_t(j)], u_k(j));
  double y = c_;
  for (int i = 0; i < orders_.na; ++i) y += a_(i) * s.y_past(i);
  for (int j = 0; j < inputs(); ++j) {
    const auto& bj = b_[std::size_t(j)];
    const auto& up = s.u_past[std::size_t(j)];
    const int d = orders_.delay[std::size_t(j)];
    for (Eigen::Index l = 0; l < bj.size(); ++l) y += bj(l) * up(d + l);
  }
  shift_in(s.y_past, y);
  return y;
}

Eigen::VectorXd ArxModel::simulate(const Eigen::MatrixXd& u, const Eigen::VectorXd& y_initial) const {
  PANTO_CHECK(u.cols() == inputs(), "one input column per model input");
  const Eigen::Index n = u.rows(), n0 = std::min<Eigen::Index>(orders_.first_free_sample(), n);
  PANTO_CHECK(y_initial.size() >= n0, "initial outputs for the first lags");
  State s = rest_state(Eigen::VectorXd::Zero(inputs()));
  Eigen::VectorXd y(n);
  for (Eigen::Index k = 0; k < n0; ++k) {
    y(k) = y_initial(k);
    push(s, u.row(k).transpose(), y(k));
  }
  for (Eigen::Index k = n0; k < n; ++k) y(k) = step(s, u.row(k).transpose());
  return y;
}

Eigen::VectorXd ArxModel::predict_one_step(const Eigen::MatrixXd& u, const Eigen::VectorXd& y) const {
  PANTO_CHECK(u.cols() == inputs() && u.rows() == y.size(), "inputs and outputs aligned");
  const Eigen::Index n = y.size(), n0 = std::min<Eigen::Index>(orders_.first_free_sample(), n);
  State s = rest_state(Eigen::VectorXd::Zero(inputs()));
  Eigen::VectorXd yhat(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (k < n0) {
      yhat(k) = y(k);
      push(s, u.row(k).transpose(), y(k));
    } else {
      yhat(k) = step(s, u.row(k).transpose());
      s.y_past(0) = y(k);  // the measured output, not the prediction, is the next step's lag
    }
  }
  return yhat;
}

Eigen::VectorXcd ArxModel::poles() const {
  const int n = orders_.na;
  if (n == 0) return Eigen::VectorXcd(0);
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  companion.row(0) = a_.transpose();
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  return Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
}

bool ArxModel::is_stable(double margin) const {
  const Eigen::VectorXcd p = poles();
  for (Eigen::Index i = 0; i < p.size(); ++i)
    if (!(std::abs(p(i)) < 1.0 - margin)) return false;
  return true;
}

double ArxModel::steady_state_output(const Eigen::VectorXd& u) const {
  PANTO_CHECK(u.size() == inputs(), "one value per input");
  double num = c_;
  for (int j = 0; j < inputs(); ++j) num += b_[std::size_t(j)].sum() * u(j);
  return num / (1.0 - a_.sum());
}

double ArxModel::direct_feedthrough(int input) const {
  const auto j = std::size_t(input);
  return orders_.delay[j] == 0 && orders_.nb[j] > 0 ? b_[j](0) : 0.0;
}

std::complex<double> ArxModel::frequency_response(int input, double f_Hz, double Ts) const {
  const auto j = std::size_t(input);
  const double w = 2.0 * std::numbers::pi * f_Hz * Ts;
  auto z_inv = [&](int m) { return std::polar(1.0, -w * m); };
  std::complex<double> A = 1.0, B = 0.0;
  for (int i = 1; i <= orders_.na; ++i) A -= a_(i - 1) * z_inv(i);
  for (int l = 0; l < orders_.nb[j]; ++l) B += b_[j](l) * z_inv(orders_.delay[j] + l);
  return B / A;
}

std::vector<ArxModel::FrequencyPoint> ArxModel::frequency_response(int input, const std::vector<double>& f_Hz,
                                                                   double Ts) const {
  std::vector<FrequencyPoint> out;
  for (double f : f_Hz) {
    const std::complex<double> g = frequency_response(input, f, Ts);
    out.push_back({f, std::abs(g), std::arg(g)});
  }
  return out;
}

}  // namespace panto::rom
