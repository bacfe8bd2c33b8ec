#include "rom/surrogate_aero.h"

#include <algorithm>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/binary_io.h"
#include "core/config.h"
#include "core/error.h"

namespace panto::rom {
namespace {

constexpr std::int64_t kStateVersion = 2;  // 2: the inputs' origins
const std::string kStateTag = "rom::SurrogateAero";

std::mt19937_64 noise_engine(std::uint64_t seed, std::size_t output) {
  // One stream per output from one seed: seed_seq's mixing is fixed by the standard.
  std::seed_seq seq{std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32), std::uint32_t(output)};
  return std::mt19937_64(seq);
}

}  // namespace

SurrogateAero::SurrogateAero(SurrogateModel model, SurrogateAeroSettings settings, int dof)
    : m_(std::move(model)), s_(std::move(settings)), dof_(dof) {
  if (m_.form != SurrogateForm::kPhysical)
    throw InputError("surrogate.form", "\"dimensionless\"", "a physical model (rom::at_speed gives it for a flow speed)");
  m_.check();
  const std::size_t nu = m_.inputs.size(), ny = m_.outputs.size();
  if (s_.inputs.size() != nu)
    throw InputError("surrogate.inputs", std::to_string(s_.inputs.size()) + " bindings",
                     "expected one per model input (" + std::to_string(nu) + ")");
  if (s_.outputs.size() != ny)
    throw InputError("surrogate.outputs", std::to_string(s_.outputs.size()) + " bindings",
                     "expected one per model output (" + std::to_string(ny) + ")");
  const std::string masses = "expected a mass index 0.." + std::to_string(dof - 1);
  for (std::size_t j = 0; j < nu; ++j) {
    const auto& b = s_.inputs[j];
    const std::string f = "surrogate.inputs[" + std::to_string(j) + "]";
    if (b.mass < 0 || b.mass >= dof) throw InputError(f + ".mass", std::to_string(b.mass), masses);
    if (b.relative_to >= dof || b.relative_to == b.mass)
      throw InputError(f + ".relative_to", std::to_string(b.relative_to), masses + " other than the mass, or -1");
    const bool displacement = b.quantity == SurrogateInputBinding::Quantity::kDisplacement;
    const std::string unit = displacement ? "m" : "m/s";
    if (m_.inputs[j].unit != unit)
      throw InputError(f + ".quantity", displacement ? "displacement" : "velocity",
                       "model input '" + m_.inputs[j].name + "' is in " + m_.inputs[j].unit + ", expected " + unit);
  }
  for (std::size_t o = 0; o < ny; ++o) {
    const auto& b = s_.outputs[o];
    const std::string f = "surrogate.outputs[" + std::to_string(o) + "]";
    if (b.mass < 0 || b.mass >= dof) throw InputError(f + ".mass", std::to_string(b.mass), masses);
    if (!(b.span_m > 0)) throw InputError(f + ".span_m", format_value(b.span_m), "must be > 0");
    if (m_.outputs[o].unit != "N/m")
      throw InputError(f, "'" + m_.outputs[o].name + "' in " + m_.outputs[o].unit, "expected a lift per span in N/m");
  }
  for (std::size_t o = 0; o < ny; ++o)
    for (std::size_t j = 0; j < nu; ++j) feedthrough_.push_back(m_.outputs[o].model.direct_feedthrough(int(j)));

  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof);
  u_prev_ = u_held_ = u_now_ = model_inputs(zero, zero);
  y_held_.resize(Eigen::Index(ny));
  e_held_ = Eigen::VectorXd::Zero(Eigen::Index(ny));
  for (std::size_t o = 0; o < ny; ++o) {
    const auto& out = m_.outputs[o];
    arx_.push_back(out.model.rest_state(u_held_));
    y_held_(Eigen::Index(o)) = out.model.steady_state_output(u_held_);
    // The residual enters from the first model step on: at t = 0 the load is its deterministic
    // part, so the static equilibrium a run starts from (PcsSimulator::initialise) is that of
    // the mean load, as a hifi-coupled run's is that of its hold, not of one 1 kHz sample.
    noise_.push_back(out.noise.start(noise_engine(s_.seed, o)));
  }
}

void SurrogateAero::start(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  // the start state is the input's 0, as the zero state was before: the rest history and the
  // held inputs built for it stay what they are
  for (auto& b : s_.inputs) {
    if (!b.origin_at_start) continue;
    const Eigen::VectorXd& x = b.quantity == SurrogateInputBinding::Quantity::kDisplacement ? q : v;
    b.origin = b.relative_to >= 0 ? x(b.mass) - x(b.relative_to) : x(b.mass);
  }
}

double SurrogateAero::model_input(std::size_t j, const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  const auto& b = s_.inputs[j];
  const Eigen::VectorXd& x = b.quantity == SurrogateInputBinding::Quantity::kDisplacement ? q : v;
  const double raw = (b.relative_to >= 0 ? x(b.mass) - x(b.relative_to) : x(b.mass)) - b.origin;
  return (raw - m_.inputs[j].offset) / m_.inputs[j].scale;
}

Eigen::VectorXd SurrogateAero::model_inputs(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  Eigen::VectorXd u(Eigen::Index(s_.inputs.size()));
  for (std::size_t j = 0; j < s_.inputs.size(); ++j) u(Eigen::Index(j)) = model_input(j, q, v);
  return u;
}

double SurrogateAero::physical_output(std::size_t o, double y) const {
  return m_.outputs[o].mean + m_.outputs[o].scale * y;
}

void SurrogateAero::forces(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
  // Called every pcs step, so nothing is allocated: each input is recomputed per output.
  out.setZero(dof_);
  const std::size_t nu = s_.inputs.size();
  for (std::size_t o = 0; o < s_.outputs.size(); ++o) {
    double y = y_held_(Eigen::Index(o));
    for (std::size_t j = 0; j < nu; ++j)
      y += feedthrough_[o * nu + j] * (model_input(j, q, v) - u_held_(Eigen::Index(j)));
    out(s_.outputs[o].mass) += s_.outputs[o].span_m * physical_output(o, y + e_held_(Eigen::Index(o)));
  }
}

Eigen::VectorXd SurrogateAero::mean_forces(double, double, int dof) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dof);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof_);
  const Eigen::VectorXd u0 = model_inputs(zero, zero);
  for (std::size_t o = 0; o < s_.outputs.size(); ++o)
    f(s_.outputs[o].mass) += s_.outputs[o].span_m * physical_output(o, m_.outputs[o].model.steady_state_output(u0));
  return f;
}

void SurrogateAero::commit(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  // Into vectors sized at construction: nothing is allocated per step.
  for (std::size_t j = 0; j < s_.inputs.size(); ++j) u_now_(Eigen::Index(j)) = model_input(j, q, v);
  const double Ts = m_.sample_time_s, tolerance = 1e-6 * Ts;
  while (double(k_ + 1) * Ts <= t + tolerance) {
    const double t_k = double(k_ + 1) * Ts;
    if (std::abs(t - t_k) > tolerance && t > t_prev_s_) {
      const double w = std::clamp((t_k - t_prev_s_) / (t - t_prev_s_), 0.0, 1.0);
      u_held_ = u_prev_ + w * (u_now_ - u_prev_);
    } else {
      u_held_ = u_now_;
    }
    for (std::size_t o = 0; o < m_.outputs.size(); ++o) {
      y_held_(Eigen::Index(o)) = m_.outputs[o].model.step(arx_[o], u_held_);
      if (s_.noise) e_held_(Eigen::Index(o)) = m_.outputs[o].noise.step(noise_[o]);
    }
    ++k_;
  }
  t_prev_s_ = t;
  u_prev_ = u_now_;
}

Eigen::VectorXd SurrogateAero::held_outputs_N_per_m() const {
  Eigen::VectorXd y(y_held_.size());
  for (Eigen::Index o = 0; o < y.size(); ++o) y(o) = physical_output(std::size_t(o), y_held_(o) + e_held_(o));
  return y;
}

void SurrogateAero::save(std::ostream& o) const {
  binary::write(o, std::int64_t(kStateTag.size()));
  o.write(kStateTag.data(), std::streamsize(kStateTag.size()));
  binary::write(o, kStateVersion);
  binary::write(o, std::int64_t(k_));
  binary::write(o, t_prev_s_);
  binary::write(o, u_prev_);
  binary::write(o, u_held_);
  binary::write(o, y_held_);
  binary::write(o, e_held_);
  for (const auto& b : s_.inputs) binary::write(o, b.origin);
  for (std::size_t i = 0; i < arx_.size(); ++i) {
    binary::write(o, arx_[i].y_past);
    for (const auto& u : arx_[i].u_past) binary::write(o, u);
    m_.outputs[i].noise.save(o, noise_[i]);
  }
}

void SurrogateAero::load(std::istream& in) {
  std::int64_t n = 0;
  binary::read(in, n);
  std::string tag(std::size_t(std::clamp<std::int64_t>(n, 0, 64)), '\0');
  if (n != std::int64_t(kStateTag.size()) || !in.read(tag.data(), std::streamsize(tag.size())) || tag != kStateTag)
    throw std::runtime_error("the load-model record is not a surrogate's (" + describe() + ")");
  std::int64_t version = 0, k = 0;
  binary::read(in, version);
  if (version != kStateVersion)
    throw std::runtime_error("surrogate state version " + std::to_string(version) + ": this build reads version " +
                             std::to_string(kStateVersion));
  binary::read(in, k);
  k_ = long(k);
  binary::read(in, t_prev_s_);
  const Eigen::Index nu = Eigen::Index(s_.inputs.size()), ny = Eigen::Index(s_.outputs.size());
  binary::read(in, u_prev_, nu);
  binary::read(in, u_held_, nu);
  binary::read(in, y_held_, ny);
  binary::read(in, e_held_, ny);
  for (auto& b : s_.inputs) binary::read(in, b.origin);
  for (std::size_t i = 0; i < arx_.size(); ++i) {
    binary::read(in, arx_[i].y_past, arx_[i].y_past.size());
    for (auto& u : arx_[i].u_past) binary::read(in, u, u.size());
    m_.outputs[i].noise.load(in, noise_[i]);
  }
}

std::string SurrogateAero::describe() const {
  std::ostringstream s;
  s << "surrogate (" << m_.outputs.size() << " outputs, Ts = " << m_.sample_time_s << " s, "
    << (s_.noise ? "noise seed " + std::to_string(s_.seed) : std::string("no noise")) << ")";
  return s.str();
}

}  // namespace panto::rom
