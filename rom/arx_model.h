// A discrete-time linear model of one output driven by several inputs (MISO), the ARX /
// output-error structure of Ljung, "System Identification: Theory for the User" (2nd ed.,
// 1999), §4.2:
//   y_k = Σ_{i=1..na} a_i y_{k−i} + Σ_j Σ_{l=0..nb_j−1} b_{j,l} u_{j, k−d_j−l} + c,
// i.e. A(q) y = Σ_j q^{−d_j} B_j(q) u_j + c with A(q) = 1 − Σ a_i q^{−i}, B_j(q) = Σ_l b_{j,l} q^{−l}
// and q^{−1} the one-sample delay at the model's sample time Ts. A MIMO model is one such
// model per output (a diagonal A): outputs are coupled only through the shared inputs.
//
// The structure is the same whether it was fitted as ARX (equation error, linear least
// squares: fit/arx_ls.h) or as output error (simulation error, fit/arx_oe.h); what differs is
// how it is used. `simulate` runs it on its own past outputs (the surrogate's use);
// `predict_one_step` feeds it measured past outputs. Valid for small motions about the
// training state (linear in the inputs); amplitude dependence and hysteresis are left out.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace panto::rom {

struct ArxOrders {
  int na = 0;              ///< number of past outputs (poles)
  std::vector<int> nb;     ///< per input: number of input taps (0: input unused)
  std::vector<int> delay;  ///< per input: d_j ≥ 0 samples before the first tap

  int inputs() const { return int(nb.size()); }
  int b_count() const;
  /// Coefficients in θ = [a_1..a_na, b_{1,0}..b_{1,nb_1−1}, …, c]; c only `with_constant`.
  int parameters(bool with_constant) const { return na + b_count() + (with_constant ? 1 : 0); }
  /// The longest input lag, max_j (d_j + nb_j − 1), and −1 when no input is used.
  int max_input_lag() const;
  /// The first sample whose lags all lie in the series: max(na, max_input_lag()).
  int first_free_sample() const;
  /// Throws InputError naming `field` for negative orders, a delay list of another length.
  void check(const std::string& field) const;
  bool operator==(const ArxOrders&) const = default;
};

class ArxModel {
 public:
  ArxModel() = default;
  /// a: na values; b: one vector of nb_j taps per input.
  ArxModel(ArxOrders orders, Eigen::VectorXd a, std::vector<Eigen::VectorXd> b, double c = 0);
  /// From θ in the order of ArxOrders::parameters; c = 0 unless `with_constant`.
  static ArxModel from_parameters(const ArxOrders& orders, const Eigen::VectorXd& theta, bool with_constant);

  const ArxOrders& orders() const { return orders_; }
  int inputs() const { return orders_.inputs(); }
  const Eigen::VectorXd& a() const { return a_; }
  const std::vector<Eigen::VectorXd>& b() const { return b_; }
  double c() const { return c_; }
  Eigen::VectorXd parameters(bool with_constant) const;
  /// "a1", …, "b0_0" (input 0, tap 0), …, "c": the names of θ's entries.
  std::vector<std::string> parameter_names(bool with_constant) const;

  /// The lags one step needs, newest first: y_past(i) = y_{k−1−i}; u_past[j](m) = u_{j,k−m},
  /// m = 0..d_j+nb_j−1 (m = 0 is the current input).
  struct State {
    Eigen::VectorXd y_past;
    std::vector<Eigen::VectorXd> u_past;
  };
  /// The history of a model at rest with constant inputs u (its steady-state output).
  State rest_state(const Eigen::VectorXd& u) const;
  /// Shifts u_k into the history, returns y_k and shifts it in too. Every simulation (free
  /// run, the surrogate in pcs) goes through here, so they agree bit for bit.
  double step(State& s, const Eigen::VectorXd& u_k) const;
  /// Shifts a measured pair (u_k, y_k) into the history without computing anything.
  void push(State& s, const Eigen::VectorXd& u_k, double y_k) const;

  /// Free run on inputs u (samples × inputs): the first first_free_sample() outputs are taken
  /// from `y_initial` (measured), every later one from the model's own past outputs.
  Eigen::VectorXd simulate(const Eigen::MatrixXd& u, const Eigen::VectorXd& y_initial) const;
  /// One-step-ahead prediction from measured past outputs; the first first_free_sample()
  /// entries are copies of y.
  Eigen::VectorXd predict_one_step(const Eigen::MatrixXd& u, const Eigen::VectorXd& y) const;

  /// Zeros of z^na A(1/z) = z^na − a_1 z^{na−1} − … − a_na: eigenvalues of the companion matrix.
  Eigen::VectorXcd poles() const;
  /// Every pole strictly inside the circle of radius 1 − margin.
  bool is_stable(double margin = 0.0) const;
  /// (Σ_j B_j(1) u_j + c) / A(1): the output a constant input settles to (stable models).
  double steady_state_output(const Eigen::VectorXd& u) const;
  /// b_{j,0} when d_j = 0, else 0: the part of y_k that the current input moves directly.
  double direct_feedthrough(int input) const;

  /// G_j(e^{iωTs}) = e^{−iωTs d_j} B_j(e^{iωTs}) / A(e^{iωTs}), ω = 2πf: the response of the
  /// output to a sinusoid of input j (gain |G|, phase arg G, in (−π, π]).
  std::complex<double> frequency_response(int input, double frequency_Hz, double sample_time_s) const;
  struct FrequencyPoint {
    double frequency_Hz = 0;
    double gain = 0;       ///< output unit per input unit
    double phase_rad = 0;  ///< in (−π, π]; negative: the output lags
  };
  std::vector<FrequencyPoint> frequency_response(int input, const std::vector<double>& frequencies_Hz,
                                                 double sample_time_s) const;

 private:
  ArxOrders orders_;
  Eigen::VectorXd a_;
  std::vector<Eigen::VectorXd> b_;
  double c_ = 0;
};

}  // namespace panto::rom
