#include "hifi/coupling/coupling.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/binary_io.h"
#include "core/units.h"

namespace panto::hifi {

Eigen::VectorXd interface_displacement_m(const Motions& m) {
  Eigen::VectorXd x(2 * Eigen::Index(m.size()));
  for (std::size_t i = 0; i < m.size(); ++i) x.segment<2>(2 * Eigen::Index(i)) = m[i].displacement_m;
  return x;
}

Motions blend(const Motions& a, const Motions& b, double omega) {
  PANTO_CHECK(a.size() == b.size(), "motions of the same components");
  Motions out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    out[i].displacement_m = a[i].displacement_m + omega * (b[i].displacement_m - a[i].displacement_m);
    out[i].velocity_mps = a[i].velocity_mps + omega * (b[i].velocity_mps - a[i].velocity_mps);
    out[i].acceleration_mps2 =
        a[i].acceleration_mps2 + omega * (b[i].acceleration_mps2 - a[i].acceleration_mps2);
  }
  return out;
}

namespace {

void check_forces(const SectionForces& f, std::size_t n, const std::string& who) {
  if (f.size() != n)
    throw InputError(who + " forces", std::to_string(f.size()) + " components",
                     "expected " + std::to_string(n) + " (one per moving component)");
  for (const auto& v : f)
    if (!v.allFinite())
      throw InputError(who + " forces", "non-finite", "the flow solver returned NaN or Inf");
}

// Checkpoint records: a tag naming the model, then motions and forces as doubles.
void write_tag(std::ostream& o, const std::string& tag) { binary::write_tag(o, tag); }
void expect_tag(std::istream& i, const std::string& tag) {
  binary::expect_tag(i, tag, "checkpoint holds the state of another structure model");
}
void write_motions(std::ostream& o, const Motions& m, const SectionForces& f) {
  binary::write(o, std::int64_t(m.size()));
  for (const auto& c : m)
    for (const Eigen::Vector2d* v : {&c.displacement_m, &c.velocity_mps, &c.acceleration_mps2}) {
      binary::write(o, v->x());
      binary::write(o, v->y());
    }
  binary::write(o, f);
}
void read_motions(std::istream& i, Motions& m, SectionForces& f) {
  std::int64_t n = 0;
  binary::read(i, n);
  if (std::size_t(n) != m.size())
    throw std::runtime_error("checkpoint holds " + std::to_string(n) + " moving components where the case has " +
                             std::to_string(m.size()));
  for (auto& c : m)
    for (Eigen::Vector2d* v : {&c.displacement_m, &c.velocity_mps, &c.acceleration_mps2}) {
      binary::read(i, v->x());
      binary::read(i, v->y());
    }
  binary::read(i, f, m.size());
}

Eigen::Vector2d vec2(const std::vector<double>& v, const std::string& key, ConfigSection s) {
  if (v.size() != 2) s.fail(key, "expected two numbers (x, y)");
  return {v[0], v[1]};
}

}  // namespace

// ---------------------------------------------------------------------------------------------

SpringMassDamperConfig SpringMassDamperConfig::from_body(double mass_kg, double stiffness_N_per_m,
                                                         double damping_Ns_per_m, double length_m) {
  if (!(length_m > 0)) throw InputError("length_m", format_value(length_m), "must be > 0");
  SpringMassDamperConfig c;
  c.mass_kg_per_m = mass_kg / length_m;
  c.stiffness_N_per_m2 = Eigen::Vector2d::Constant(stiffness_N_per_m / length_m);
  c.damping_Ns_per_m2 = Eigen::Vector2d::Constant(damping_Ns_per_m / length_m);
  return c;
}

SpringMassDamperConfig SpringMassDamperConfig::from_config(ConfigSection s, double time_step_s) {
  SpringMassDamperConfig c;
  c.name = s.string("name");
  const auto dofs = s.strings("dofs");
  c.free = {false, false};
  for (const auto& d : dofs) {
    if (d == "x") c.free[0] = true;
    else if (d == "y") c.free[1] = true;
    else s.fail("dofs", "expected a list of \"x\" and/or \"y\"");
  }
  if (!c.free[0] && !c.free[1]) s.fail("dofs", "expected at least one of \"x\", \"y\"");
  c.mass_kg_per_m = s.number("mass_kg_per_m");
  c.stiffness_N_per_m2 = vec2(s.numbers("stiffness_N_per_m2"), "stiffness_N_per_m2", s);
  c.damping_Ns_per_m2 = vec2(s.numbers("damping_Ns_per_m2"), "damping_Ns_per_m2", s);
  c.initial_displacement_m = vec2(s.numbers("initial_displacement_m"), "initial_displacement_m", s);
  c.initial_velocity_mps = vec2(s.numbers("initial_velocity_mps"), "initial_velocity_mps", s);
  c.time_step_s = time_step_s;
  c.validate();
  return c;
}

void SpringMassDamperConfig::validate() const {
  const std::string p = "structure." + name + ".";
  if (!(mass_kg_per_m > 0)) throw InputError(p + "mass_kg_per_m", format_value(mass_kg_per_m), "must be > 0");
  for (int d = 0; d < 2; ++d) {
    const std::string i = d == 0 ? "[0]" : "[1]";
    if (!(stiffness_N_per_m2(d) >= 0))
      throw InputError(p + "stiffness_N_per_m2" + i, format_value(stiffness_N_per_m2(d)), "must be >= 0");
    if (!(damping_Ns_per_m2(d) >= 0))
      throw InputError(p + "damping_Ns_per_m2" + i, format_value(damping_Ns_per_m2(d)), "must be >= 0");
  }
  if (!(time_step_s > 0)) throw InputError(p + "time_step_s", format_value(time_step_s), "must be > 0");
  if (!(newmark.beta > 0 && newmark.gamma >= 0.5))
    throw InputError(p + "newmark", "beta " + format_value(newmark.beta) + ", gamma " + format_value(newmark.gamma),
                     "expected beta > 0 and gamma >= 0.5");
}

double SpringMassDamperConfig::natural_frequency_Hz(int dof, double added_mass_kg_per_m) const {
  return std::sqrt(stiffness_N_per_m2(dof) / (mass_kg_per_m + added_mass_kg_per_m)) / (2 * kPi);
}

double SpringMassDamperConfig::damping_ratio(int dof, double added_mass_kg_per_m) const {
  return damping_Ns_per_m2(dof) /
         (2 * std::sqrt(stiffness_N_per_m2(dof) * (mass_kg_per_m + added_mass_kg_per_m)));
}

SpringMassDamper::SpringMassDamper(SpringMassDamperConfig c, Eigen::Vector2d f0)
    : c_(std::move(c)), names_{c_.name}, now_(1), trial_(1), force_now_{f0}, force_trial_{f0} {
  c_.validate();
  if (!f0.allFinite()) throw InputError("initial_force_N_per_m", "non-finite", "expected finite forces");
  ComponentMotion& m = now_[0];
  for (int d = 0; d < 2; ++d) {
    if (!c_.free[std::size_t(d)]) continue;
    m.displacement_m(d) = c_.initial_displacement_m(d);
    m.velocity_mps(d) = c_.initial_velocity_mps(d);
    m.acceleration_mps2(d) = (f0(d) - c_.damping_Ns_per_m2(d) * m.velocity_mps(d) -
                              c_.stiffness_N_per_m2(d) * m.displacement_m(d)) / c_.mass_kg_per_m;
  }
  trial_ = now_;
}

void SpringMassDamper::advance(const SectionForces& f) {
  check_forces(f, 1, "structure." + c_.name);
  // Newmark in acceleration form, force at tⁿ⁺¹:
  //   x* = xⁿ + Δt vⁿ + (½ − β) Δt² aⁿ,   v* = vⁿ + (1 − γ) Δt aⁿ,
  //   (m + γΔt c + βΔt² k) aⁿ⁺¹ = f − c v* − k x*,
  //   xⁿ⁺¹ = x* + βΔt² aⁿ⁺¹,   vⁿ⁺¹ = v* + γΔt aⁿ⁺¹.
  const double dt = c_.time_step_s, b = c_.newmark.beta, g = c_.newmark.gamma, m = c_.mass_kg_per_m;
  const ComponentMotion& n = now_[0];
  ComponentMotion& t = trial_[0];
  for (int d = 0; d < 2; ++d) {
    if (!c_.free[std::size_t(d)]) continue;
    const double k = c_.stiffness_N_per_m2(d), c = c_.damping_Ns_per_m2(d);
    const double xs = n.displacement_m(d) + dt * n.velocity_mps(d) + (0.5 - b) * dt * dt * n.acceleration_mps2(d);
    const double vs = n.velocity_mps(d) + (1 - g) * dt * n.acceleration_mps2(d);
    const double a = (f[0](d) - c * vs - k * xs) / (m + g * dt * c + b * dt * dt * k);
    t.acceleration_mps2(d) = a;
    t.displacement_m(d) = xs + b * dt * dt * a;
    t.velocity_mps(d) = vs + g * dt * a;
  }
  force_trial_ = f;
  has_trial_ = true;
}

void SpringMassDamper::commit() {
  PANTO_CHECK(has_trial_, "commit() without advance()");
  now_ = trial_;
  force_now_ = force_trial_;
  t_s_ += c_.time_step_s;
  has_trial_ = false;
}

void SpringMassDamper::save(std::ostream& o) const {
  write_tag(o, "spring_mass_damper");
  binary::write(o, t_s_);
  write_motions(o, now_, force_now_);
}

void SpringMassDamper::load(std::istream& i) {
  expect_tag(i, "spring_mass_damper");
  binary::read(i, t_s_);
  read_motions(i, now_, force_now_);
  trial_ = now_;
  force_trial_ = force_now_;
  has_trial_ = false;
}

double SpringMassDamper::energy_J_per_m() const {
  const ComponentMotion& n = now_[0];
  return 0.5 * c_.mass_kg_per_m * n.velocity_mps.squaredNorm() +
         0.5 * n.displacement_m.cwiseProduct(n.displacement_m).dot(c_.stiffness_N_per_m2);
}

void HarmonicMotionConfig::validate() const {
  const std::string p = "structure." + name + ".";
  if (!amplitude_m.allFinite()) throw InputError(p + "amplitude_m", "non-finite", "expected two finite numbers");
  if (!(frequency_Hz > 0)) throw InputError(p + "frequency_Hz", format_value(frequency_Hz), "must be > 0");
  if (!(time_step_s > 0)) throw InputError(p + "time_step_s", format_value(time_step_s), "must be > 0");
}

PrescribedMotion::PrescribedMotion(std::string name, double time_step_s)
    : names_{std::move(name)}, dt_s_(time_step_s), force_now_(1, Eigen::Vector2d::Zero()), force_trial_(force_now_) {}

void PrescribedMotion::advance(const SectionForces& f) {
  check_forces(f, 1, "structure." + names_.front());
  trial_ = {at(double(step_ + 1) * dt_s_)};  // t from the step count: no drift
  force_trial_ = f;
  has_trial_ = true;
}

void PrescribedMotion::commit() {
  PANTO_CHECK(has_trial_, "commit() without advance()");
  now_ = trial_;
  force_now_ = force_trial_;
  ++step_;
  has_trial_ = false;
}

void PrescribedMotion::save(std::ostream& o) const {
  write_tag(o, "prescribed_motion");
  binary::write(o, std::int64_t(step_));
  write_motions(o, now_, force_now_);
}

void PrescribedMotion::load(std::istream& i) {
  expect_tag(i, "prescribed_motion");
  std::int64_t s = 0;
  binary::read(i, s);
  step_ = long(s);
  read_motions(i, now_, force_now_);
  trial_ = now_;
  force_trial_ = force_now_;
  has_trial_ = false;
}

HarmonicMotion::HarmonicMotion(HarmonicMotionConfig c) : PrescribedMotion(c.name, c.time_step_s), c_(std::move(c)) {
  c_.validate();
  start();
}

ComponentMotion HarmonicMotion::at(double t) const {
  ComponentMotion m;
  const double w = 2 * kPi * c_.frequency_Hz;
  for (int d = 0; d < 2; ++d) {
    const double th = w * t + c_.phase_rad(d), A = c_.amplitude_m(d);
    m.displacement_m(d) = A * std::sin(th);
    m.velocity_mps(d) = A * w * std::cos(th);
    m.acceleration_mps2(d) = -A * w * w * std::sin(th);
  }
  return m;
}

ConstantVelocityMotion::ConstantVelocityMotion(std::string name, Eigen::Vector2d velocity_mps, double time_step_s)
    : PrescribedMotion(name, time_step_s), U_(velocity_mps) {
  if (!U_.allFinite()) throw InputError("structure." + name + ".velocity_mps", "non-finite", "expected two finite numbers");
  if (!(time_step_s > 0)) throw InputError("structure." + name + ".time_step_s", format_value(time_step_s), "must be > 0");
  start();
}

ComponentMotion ConstantVelocityMotion::at(double t) const {
  ComponentMotion m;
  m.displacement_m = U_ * t;
  m.velocity_mps = U_;
  m.acceleration_mps2.setZero();
  return m;
}

void TableMotionConfig::validate() const {
  const std::size_t n = time_s.size();
  if (n < 2) throw InputError(source, std::to_string(n) + " rows", "expected at least 2 samples of the motion");
  if (displacement_m.size() != n || (!velocity_mps.empty() && velocity_mps.size() != n))
    throw InputError(source, "columns of unequal length", "one displacement (and velocity) per time");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time_s[i]) || !displacement_m[i].allFinite() || (!velocity_mps.empty() && !velocity_mps[i].allFinite()))
      throw InputError(source, "row " + std::to_string(i + 1), "expected finite numbers");
    if (i > 0 && !(time_s[i] > time_s[i - 1]))
      throw InputError(source + " time_s", format_value(time_s[i]) + " after " + format_value(time_s[i - 1]),
                       "strictly increasing times");
  }
  if (!(time_step_s > 0)) throw InputError("structure." + name + ".time_step_s", format_value(time_step_s), "must be > 0");
}

TableMotion::TableMotion(TableMotionConfig c) : PrescribedMotion(c.name, c.time_step_s), c_(std::move(c)) {
  c_.validate();
  if (c_.velocity_mps.empty()) {
    const std::size_t n = c_.time_s.size();
    c_.velocity_mps.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == n ? i : i + 1;
      c_.velocity_mps[i] = (c_.displacement_m[hi] - c_.displacement_m[lo]) / (c_.time_s[hi] - c_.time_s[lo]);
    }
  }
  start();
}

ComponentMotion TableMotion::at(double t) const {
  const auto& T = c_.time_s;
  const double tol = 1e-9 * std::max(1.0, std::abs(T.back()));
  if (t > T.back() + tol)
    throw InputError(c_.source, "ends at t = " + format_value(T.back()) + " s",
                     "samples up to t = " + format_value(t) + " s (solver.end_time_s)");
  ComponentMotion m;
  if (t <= T.front()) {
    m.displacement_m = c_.displacement_m.front();
    m.velocity_mps = c_.velocity_mps.front();
    m.acceleration_mps2.setZero();
    return m;
  }
  const std::size_t i = std::size_t(std::upper_bound(T.begin(), T.end(), t) - T.begin());  // T[i-1] < t <= T[i]
  const std::size_t hi = std::min(i, T.size() - 1), lo = hi - 1;
  const double h = T[hi] - T[lo], w = std::clamp((t - T[lo]) / h, 0.0, 1.0);
  m.displacement_m = (1 - w) * c_.displacement_m[lo] + w * c_.displacement_m[hi];
  m.velocity_mps = (1 - w) * c_.velocity_mps[lo] + w * c_.velocity_mps[hi];
  m.acceleration_mps2 = (c_.velocity_mps[hi] - c_.velocity_mps[lo]) / h;
  return m;
}

// ---------------------------------------------------------------------------------------------

CouplingConfig CouplingConfig::from_config(ConfigSection s) {
  CouplingConfig c;
  c.max_iterations = int(s.integer("max_iterations"));
  c.tolerance_m = s.number("tolerance_m");
  c.relative_tolerance = s.number("relative_tolerance");
  c.acceleration_tolerance_mps2 = s.number("acceleration_tolerance_mps2");
  c.aitken = s.choice<CouplingRelaxation>("relaxation") == CouplingRelaxation::kAitken;
  c.initial_omega = s.number("initial_omega");
  c.max_first_omega = s.number("max_first_omega");
  c.max_omega = s.number("max_omega");
  c.validate();
  return c;
}

void CouplingConfig::validate() const {
  if (max_iterations < 1)
    throw InputError("coupling.max_iterations", std::to_string(max_iterations), "must be >= 1");
  if (!(tolerance_m >= 0)) throw InputError("coupling.tolerance_m", format_value(tolerance_m), "must be >= 0");
  if (!(relative_tolerance >= 0))
    throw InputError("coupling.relative_tolerance", format_value(relative_tolerance), "must be >= 0");
  if (!(acceleration_tolerance_mps2 >= 0))
    throw InputError("coupling.acceleration_tolerance_mps2", format_value(acceleration_tolerance_mps2), "must be >= 0");
  if (!(initial_omega > 0 && initial_omega <= 2))
    throw InputError("coupling.initial_omega", format_value(initial_omega), "must be in (0, 2]");
  if (!(max_first_omega > 0)) throw InputError("coupling.max_first_omega", format_value(max_first_omega), "must be > 0");
  if (!(max_omega >= max_first_omega))
    throw InputError("coupling.max_omega", format_value(max_omega), "must be >= max_first_omega");
}

AitkenRelaxation::AitkenRelaxation(CouplingConfig c) : c_(c), omega_(c.initial_omega) { c_.validate(); }

void AitkenRelaxation::begin_step() {
  k_ = 0;
  r_prev_.resize(0);
}

void AitkenRelaxation::save(std::ostream& o) const {
  write_tag(o, "aitken");
  binary::write(o, omega_);
  binary::write(o, std::int64_t(first_step_ ? 1 : 0));
}

void AitkenRelaxation::load(std::istream& i) {
  expect_tag(i, "aitken");
  binary::read(i, omega_);
  std::int64_t f = 0;
  binary::read(i, f);
  first_step_ = f != 0;
  begin_step();
}

double AitkenRelaxation::relax(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde,
                               Eigen::VectorXd& x_next) {
  PANTO_CHECK(x.size() == x_tilde.size(), "interface vectors of one size");
  const Eigen::VectorXd r = x_tilde - x;
  if (!c_.aitken) {
    omega_ = c_.initial_omega;
  } else if (k_ == 0) {
    if (first_step_) omega_ = c_.initial_omega;
    else omega_ = std::copysign(std::min(std::abs(omega_), c_.max_first_omega), omega_);
  } else {
    const Eigen::VectorXd dr = r - r_prev_;
    const double dr2 = dr.squaredNorm();
    // dr = 0: the map did not change the residual; keep ω rather than divide by zero.
    if (dr2 > 0) omega_ = -omega_ * r_prev_.dot(dr) / dr2;
    omega_ = std::clamp(omega_, -c_.max_omega, c_.max_omega);
  }
  first_step_ = false;
  r_prev_ = r;
  ++k_;
  x_next = x + omega_ * r;
  return omega_;
}

CouplingStepSummary coupled_step(StructureModel& s, const FlowStep& flow, AitkenRelaxation& aitken) {
  const CouplingConfig& c = aitken.config();
  CouplingStepSummary out;
  aitken.begin_step();
  const Eigen::VectorXd x_n = interface_displacement_m(s.motion());
  const double dt = s.step_s();
  const double allowance = c.tolerance_m + c.acceleration_tolerance_mps2 * dt * dt / 4;
  Motions m = s.predict();
  Eigen::VectorXd x_next;
  for (int k = 0; k < c.max_iterations; ++k) {
    const SectionForces f = flow(m, k);
    s.advance(f);
    ++out.iterations;
    const Eigen::VectorXd x = interface_displacement_m(m);
    const Eigen::VectorXd x_tilde = interface_displacement_m(s.trial_motion());
    const double r = (x_tilde - x).norm();
    out.residual_m.push_back(r);
    out.increment_m = (x_tilde - x_n).norm();
    if (r <= allowance + c.relative_tolerance * out.increment_m) {
      out.converged = true;
      out.why = "tolerance";
      break;
    }
    if (k + 1 == c.max_iterations) {
      out.why = c.max_iterations == 1 ? "explicit" : "max_iterations";
      break;
    }
    // Relax the whole motion with the ω of the displacement: the iterates stay affine
    // combinations of structural states, so their velocity matches their displacement.
    out.omega.push_back(aitken.relax(x, x_tilde, x_next));
    m = blend(m, s.trial_motion(), out.omega.back());
  }
  s.commit();
  return out;
}

// ---------------------------------------------------------------------------------------------

PantographStructureConfig PantographStructureConfig::from_config(ConfigSection s) {
  PantographStructureConfig c;
  c.contact_strip_span_m = s.number("contact_strip_span_m");
  c.pan_head_span_m = s.number("pan_head_span_m");
  c.contact_strip_mass = s.string("contact_strip_mass");
  c.pan_head_mass = s.string("pan_head_mass");
  c.other_forces_N = s.numbers("other_forces_N");
  return c;
}

namespace {

int mass_index(const pcs::LumpedPantograph& p, const std::string& name, const std::string& field) {
  const auto it = std::find(p.names.begin(), p.names.end(), name);
  if (it == p.names.end()) {
    std::string list;
    for (const auto& n : p.names) list += (list.empty() ? "" : ", ") + n;
    throw InputError(field, "\"" + name + "\"", "expected a mass of the pantograph (" + list + ")");
  }
  return int(it - p.names.begin());
}

}  // namespace

void PantographStructureConfig::validate(const pcs::LumpedPantograph& p) const {
  if (!(contact_strip_span_m > 0))
    throw InputError("pantograph_coupling.contact_strip_span_m", format_value(contact_strip_span_m), "must be > 0");
  if (!(pan_head_span_m > 0))
    throw InputError("pantograph_coupling.pan_head_span_m", format_value(pan_head_span_m), "must be > 0");
  const int strip = mass_index(p, contact_strip_mass, "pantograph_coupling.contact_strip_mass");
  const int head = mass_index(p, pan_head_mass, "pantograph_coupling.pan_head_mass");
  if (strip == head)
    throw InputError("pantograph_coupling.pan_head_mass", "\"" + pan_head_mass + "\"",
                     "must differ from contact_strip_mass");
  if (!other_forces_N.empty() && int(other_forces_N.size()) != p.dof())
    throw InputError("pantograph_coupling.other_forces_N", std::to_string(other_forces_N.size()) + " values",
                     "expected " + std::to_string(p.dof()) + " (one per mass) or none");
}

PantographStructure::PantographStructure(pcs::PcsCase c, PantographStructureConfig config,
                                         const SectionForces& f0, pcs::AeroLoad* added_load)
    : case_(std::move(c)),
      cfg_(std::move(config)),
      aero_(case_.pantograph.dof()),
      with_added_(added_load ? std::make_unique<pcs::SumAero>(aero_, *added_load) : nullptr),
      frame_aero_(case_.make_frame_aero(unframed_load())),
      kin_(case_.kinematics),
      sim_(case_, load_model()),
      force_now_(f0.empty() ? SectionForces(2, Eigen::Vector2d::Zero()) : f0) {
  cfg_.validate(case_.pantograph);
  strip_ = mass_index(case_.pantograph, cfg_.contact_strip_mass, "pantograph_coupling.contact_strip_mass");
  head_ = mass_index(case_.pantograph, cfg_.pan_head_mass, "pantograph_coupling.pan_head_mass");
  // The frame pose from the mass below the pan-head, as run_pcs does.
  frame_ = std::max(0, head_ - 1);
  for (int i = 0; i < case_.pantograph.dof(); ++i)
    if (case_.pantograph.names[std::size_t(i)] == "upper_frame") frame_ = i;
  check_forces(force_now_, 2, "pantograph initial");
  force_trial_ = force_now_;
  aero_.set(lumped_forces_N(force_now_));
  sim_.initialise();
  motion_ = trial_motion_ = motions_of(sim_);
  const pcs::FourBarPose working = kin_.working_pose();
  FramePose guess;
  guess.lower_arm_angle_rad = working.delta_rad;
  guess.upper_frame_angle_rad = working.beta_rad;
  pose_ = trial_pose_ = pose_of(sim_, guess);
}

Eigen::VectorXd PantographStructure::lumped_forces_N(const SectionForces& f) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(case_.pantograph.dof());
  for (std::size_t i = 0; i < cfg_.other_forces_N.size(); ++i) out(Eigen::Index(i)) = cfg_.other_forces_N[i];
  out(strip_) += f[0].y() * cfg_.contact_strip_span_m;
  out(head_) += f[1].y() * cfg_.pan_head_span_m;
  return out;
}

Motions PantographStructure::motions_of(const pcs::PcsSimulator& s) const {
  Motions m(2);
  const int idx[2] = {strip_, head_};
  for (int i = 0; i < 2; ++i) {
    m[std::size_t(i)].displacement_m = {0.0, s.q()(idx[i])};
    m[std::size_t(i)].velocity_mps = {0.0, s.v()(idx[i])};
    m[std::size_t(i)].acceleration_mps2 = {0.0, s.a()(idx[i])};
  }
  return m;
}

FramePose PantographStructure::pose_of(const pcs::PcsSimulator& s, const FramePose& guess) const {
  pcs::FourBarPose g;
  g.delta_rad = guess.lower_arm_angle_rad;
  g.beta_rad = guess.upper_frame_angle_rad;
  const pcs::FourBarPose p = kin_.solve(s.q()(frame_), &g);
  FramePose out;
  out.lower_arm_angle_rad = p.delta_rad;
  out.upper_frame_angle_rad = p.beta_rad;
  out.pan_head_pivot_m = p.F_m;
  out.residual = p.residual;
  out.converged = p.converged;
  // Φ(δ, β) = (closure, F_y − y_F) = 0 at all times: J θ̇ = (0, ẏ_F).
  const Eigen::Vector2d rates =
      kin_.jacobian(p.delta_rad, p.beta_rad).partialPivLu().solve(Eigen::Vector2d(0.0, s.v()(frame_)));
  out.lower_arm_rate_radps = rates(0);
  out.upper_frame_rate_radps = rates(1);
  return out;
}

std::optional<Eigen::Vector2d> PantographStructure::frame_lifts_at_rest_N() const {
  const auto* f = dynamic_cast<const pcs::FrameAero*>(frame_aero_.get());
  if (!f) return std::nullopt;
  return f->lifts_at_rest_N();
}

void PantographStructure::advance(const SectionForces& f) {
  check_forces(f, 2, "pantograph");
  aero_.set(lumped_forces_N(f));
  sim_.step_trial();  // from tⁿ again
  trial_motion_ = motions_of(sim_);
  trial_pose_ = pose_of(sim_, pose_);
  force_trial_ = f;
}

void PantographStructure::commit() {
  PANTO_CHECK(sim_.has_trial(), "commit() without advance()");
  sim_.commit_step();
  motion_ = trial_motion_;
  pose_ = trial_pose_;
  force_now_ = force_trial_;
}

void PantographStructure::save(std::ostream& o) const {
  write_tag(o, "pantograph");
  binary::write(o, force_now_);
  const FramePose& p = pose_;
  for (double x : {p.lower_arm_angle_rad, p.upper_frame_angle_rad, p.lower_arm_rate_radps, p.upper_frame_rate_radps,
                   p.pan_head_pivot_m.x(), p.pan_head_pivot_m.y(), p.residual})
    binary::write(o, x);
  binary::write(o, std::int64_t(p.converged ? 1 : 0));
  sim_.save(o);
}

void PantographStructure::load(std::istream& i) {
  expect_tag(i, "pantograph");
  SectionForces f;
  binary::read(i, f, names_.size());
  FramePose p;
  for (double* x : {&p.lower_arm_angle_rad, &p.upper_frame_angle_rad, &p.lower_arm_rate_radps,
                    &p.upper_frame_rate_radps, &p.pan_head_pivot_m.x(), &p.pan_head_pivot_m.y(), &p.residual})
    binary::read(i, *x);
  std::int64_t converged = 0;
  binary::read(i, converged);
  p.converged = converged != 0;
  sim_.load(i);
  force_now_ = force_trial_ = f;
  pose_ = trial_pose_ = p;
  motion_ = trial_motion_ = motions_of(sim_);
}

}  // namespace panto::hifi
