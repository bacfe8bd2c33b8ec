#include "pcs/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <sstream>
#include <utility>

#include "core/binary_io.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/signal.h"
#include "core/units.h"
#include "pcs/kinematics.h"
#include "pcs/plausibility.h"

namespace panto::pcs {

// A pantograph displacement beyond this is no longer a vibration: the integration has blown up.
constexpr double kDivergedDisplacement_m = 10.0;

double uplift_for_mean_force(const LumpedPantograph& p, double target_N,
                             const Eigen::VectorXd& mean_aero_N, double k_mean, double yc_mean) {
  // Spring i ≥ 1 carries the load above it: (x_i − x_{i−1}) K_i = Σ_{j≥i} F_aero,j − F_c.
  const int n = p.dof();
  double x_top = yc_mean + target_N / k_mean;  // strip pressed into the mean wire
  double x1 = x_top;
  for (int i = n - 1; i >= 1; --i) {
    double load = -target_N;
    for (int j = i; j < n; ++j) load += mean_aero_N(j);
    x1 -= load / p.stiffness_N_per_m[std::size_t(i)];
  }
  return target_N - mean_aero_N.sum() + p.stiffness_N_per_m[0] * x1;
}

PcsSimulator::PcsSimulator(const PcsCase& c, AeroLoad& aero)
    : c_(c),
      aero_(aero),
      nm_(c.pantograph.mass_matrix(), c.pantograph.damping_matrix(), c.pantograph.stiffness_matrix(),
          c.time_step_s, c.newmark, c.pantograph.top()),
      cat_(c.stiffness, c.wire, c.start_position_m, c.speed_mps() * c.time_step_s) {
  const int n = c.pantograph.dof();
  f_aero_ = Eigen::VectorXd::Zero(n);
  f_ = Eigen::VectorXd::Zero(n);
}

void PcsSimulator::initialise() {
  const auto& p = c_.pantograph;
  const int n = p.dof();
  if (c_.uplift_mode == UpliftMode::kGiven) {
    uplift_ = c_.uplift_N;
  } else {
    // Mean aero forces over the evaluation window, the window the mean force is judged on.
    const Eigen::VectorXd mean_aero =
        aero_.mean_forces(c_.run_in_m / c_.speed_mps(), c_.duration_s(), n);
    uplift_ = uplift_for_mean_force(p, c_.target_mean_force_N, mean_aero,
                                    c_.mean_stiffness_N_per_m, c_.mean_wire_height_m);
  }
  t_ = 0;
  has_trial_ = false;
  cat_.reset();
  k_ = cat_.stiffness_N_per_m();
  yc_ = cat_.wire_height_m();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  aero_.forces(0.0, zero, zero, f_aero_);
  f_ = f_aero_;
  f_(0) += uplift_;
  // Static equilibrium with the strip on the wire: (K + k e eᵀ) q = f + k y_c e.
  Eigen::MatrixXd K = p.stiffness_matrix();
  K(p.top(), p.top()) += k_;
  Eigen::VectorXd rhs = f_;
  rhs(p.top()) += k_ * yc_;
  const Eigen::VectorXd q0 = K.partialPivLu().solve(rhs);
  nm_.initialise(q0, zero, f_, k_, yc_);
  aero_.start(q0, zero);
  fc_ = std::max(0.0, k_ * (q0(p.top()) - yc_));
  in_contact_ = fc_ > 0;
}

void PcsSimulator::capture(State& s) const {
  s.t_s = t_;
  s.contact_force_N = fc_;
  s.stiffness_N_per_m = k_;
  s.wire_height_m = yc_;
  s.in_contact = in_contact_;
  s.q_m = nm_.q();
  s.v_mps = nm_.v();
  s.a_mps2 = nm_.a();
  s.aero_N = f_aero_;
  s.catenary = cat_.state();
}

void PcsSimulator::restore(const State& s) {
  t_ = s.t_s;
  fc_ = s.contact_force_N;
  k_ = s.stiffness_N_per_m;
  yc_ = s.wire_height_m;
  in_contact_ = s.in_contact;
  nm_.restore(s.q_m, s.v_mps, s.a_mps2);
  f_aero_ = s.aero_N;
  cat_.restore(s.catenary);
}

void PcsSimulator::step() {
  aero_.forces(t_ + coupling_step_s(), nm_.q(), nm_.v(), f_aero_);
  f_ = f_aero_;
  f_(0) += uplift_;
  for (int s = 0; s < c_.substeps; ++s) {
    t_ += c_.time_step_s;
    cat_.advance();
    k_ = cat_.stiffness_N_per_m();
    yc_ = cat_.wire_height_m();
    const auto r = nm_.step(f_, k_, yc_);
    fc_ = r.contact_force_N;
    in_contact_ = r.in_contact;
  }
}

void PcsSimulator::advance() {
  // step_trial() + commit_step() without keeping the state at tⁿ, which only a second trial
  // of the step would need (copying it: 3–5 % of a step of the Table 1 case, measured).
  if (has_trial_) restore(committed_);
  has_trial_ = false;
  step();
  aero_.commit(t_, nm_.q(), nm_.v());
}

void PcsSimulator::step_trial() {
  if (has_trial_)
    restore(committed_);
  else
    capture(committed_);
  step();
  has_trial_ = true;
}

void PcsSimulator::commit_step() {
  PANTO_CHECK(has_trial_, "commit_step() without step_trial()");
  has_trial_ = false;
  aero_.commit(t_, nm_.q(), nm_.v());
}

namespace {

// The state record: these 8 bytes, a version word, then the fields in the order of save().
constexpr char kRecordMagic[8] = {'p', 'a', 'n', 't', 'o', 'p', 'c', 's'};
constexpr std::int64_t kRecordVersion = 1;
// A load model's state is a lag history of a few kilobytes; a larger length is a corrupt word,
// refused before it is allocated.
constexpr std::int64_t kMaxAeroRecordBytes = std::int64_t(1) << 30;

}  // namespace

void PcsSimulator::save(std::ostream& o) const {
  State s;
  if (has_trial_)
    s = committed_;
  else
    capture(s);
  o.write(kRecordMagic, sizeof kRecordMagic);
  binary::write(o, kRecordVersion);
  binary::write(o, std::int64_t(c_.pantograph.dof()));
  binary::write(o, c_.time_step_s);
  binary::write(o, std::int64_t(c_.substeps));
  binary::write(o, uplift_);
  binary::write(o, s.t_s);
  binary::write(o, s.contact_force_N);
  binary::write(o, s.stiffness_N_per_m);
  binary::write(o, s.wire_height_m);
  binary::write(o, std::int64_t(s.in_contact ? 1 : 0));
  for (const Eigen::VectorXd* v : {&s.q_m, &s.v_mps, &s.a_mps2, &s.aero_N}) binary::write(o, *v);
  const CatenaryStepper::State& k = s.catenary;
  binary::write(o, std::int64_t(k.n));
  for (int j = 0; j < 3; ++j) {
    binary::write(o, k.c[j]);
    binary::write(o, k.s[j]);
  }
  for (double x : {k.xs_m, k.bay_a_m, k.bay_b_m}) binary::write(o, x);
  binary::write(o, std::int64_t(k.bay));
  binary::write(o, k.stiffness_N_per_m);
  binary::write(o, k.wire_height_m);
  // Length-prefixed, so that a record read by another load model is caught at its end.
  std::ostringstream aero;
  aero_.save(aero);
  const std::string bytes = std::move(aero).str();
  binary::write(o, std::int64_t(bytes.size()));
  o.write(bytes.data(), std::streamsize(bytes.size()));
}

void PcsSimulator::load(std::istream& i) {
  char magic[sizeof kRecordMagic] = {};
  if (!i.read(magic, sizeof magic)) throw std::runtime_error("checkpoint truncated: no pcs simulator state record");
  if (!std::equal(magic, magic + sizeof magic, kRecordMagic))
    throw std::runtime_error("not a pcs simulator state record (it does not start with \"pantopcs\")");
  std::int64_t version = 0, dof = 0, substeps = 0;
  binary::read(i, version);
  if (version != kRecordVersion)
    throw std::runtime_error("pcs simulator state record of version " + std::to_string(version) +
                             ": this build reads version " + std::to_string(kRecordVersion));
  double dt = 0;
  binary::read(i, dof);
  binary::read(i, dt);
  binary::read(i, substeps);
  const int n = c_.pantograph.dof();
  if (dof != n || dt != c_.time_step_s || substeps != c_.substeps)
    throw std::runtime_error("pcs simulator state record of another case: written for " + std::to_string(dof) +
                             " masses, time_step_s = " + format_value(dt) + ", substeps = " + std::to_string(substeps) +
                             "; this case has " + std::to_string(n) + ", " + format_value(c_.time_step_s) + ", " +
                             std::to_string(c_.substeps));
  // Everything into locals first: a record refused before its load-model part leaves the
  // simulator as it was.
  double uplift = 0;
  State s;
  std::int64_t in_contact = 0;
  binary::read(i, uplift);
  binary::read(i, s.t_s);
  binary::read(i, s.contact_force_N);
  binary::read(i, s.stiffness_N_per_m);
  binary::read(i, s.wire_height_m);
  binary::read(i, in_contact);
  if (in_contact != 0 && in_contact != 1)
    throw std::runtime_error("corrupt pcs simulator state record: in_contact = " + std::to_string(in_contact));
  s.in_contact = in_contact == 1;
  for (Eigen::VectorXd* v : {&s.q_m, &s.v_mps, &s.a_mps2, &s.aero_N}) binary::read(i, *v, n);
  CatenaryStepper::State& k = s.catenary;
  std::int64_t steps = 0, bay = 0;
  binary::read(i, steps);
  k.n = long(steps);
  for (int j = 0; j < 3; ++j) {
    binary::read(i, k.c[j]);
    binary::read(i, k.s[j]);
  }
  for (double* x : {&k.xs_m, &k.bay_a_m, &k.bay_b_m}) binary::read(i, *x);
  binary::read(i, bay);
  if (steps < 0 || bay < 0 || std::size_t(bay) > c_.wire.dropper_positions_m.size())
    throw std::runtime_error("corrupt pcs simulator state record: catenary step " + std::to_string(steps) +
                             ", bay " + std::to_string(bay));
  k.bay = std::size_t(bay);
  binary::read(i, k.stiffness_N_per_m);
  binary::read(i, k.wire_height_m);
  std::int64_t aero_bytes = 0;
  binary::read(i, aero_bytes);
  if (aero_bytes < 0 || aero_bytes > kMaxAeroRecordBytes)
    throw std::runtime_error("corrupt pcs simulator state record: a load-model state of " +
                             std::to_string(aero_bytes) + " bytes");
  std::string bytes(std::size_t(aero_bytes), '\0');
  if (!i.read(bytes.data(), std::streamsize(bytes.size())))
    throw std::runtime_error("checkpoint truncated: the pcs simulator state record ends inside the load model's state");
  std::istringstream aero(bytes);
  aero_.load(aero);
  if (const std::streamsize left = aero.rdbuf()->in_avail(); left > 0)
    throw std::runtime_error("the load model (" + aero_.describe() + ") left " + std::to_string(left) + " of the " +
                             std::to_string(aero_bytes) +
                             " bytes of its saved state unread: the record was written with another load model");
  restore(s);
  uplift_ = uplift;
  has_trial_ = false;
}

namespace {

/// The steps of a run (the coupling step and the step counts of the case).
struct RunSteps {
  double dt_s;
  long total, run_in;
  RunSteps(const PcsCase& c, const PcsSimulator& sim)
      : dt_s(sim.coupling_step_s()),
        total(long(std::llround(c.duration_s() / dt_s))),
        run_in(long(std::llround(c.run_in_m / c.speed_mps() / dt_s))) {}
};

/// The time loop of every pcs run: `steps.total` coupling steps from the initialised simulator,
/// each step's contact force appended to `force_N` (from t = 0, so that the filter's start-up
/// edge falls in the run-in), `record(sim)` called for each step of the evaluation window.
/// Returns why the run stopped early, empty if it did not.
template <class Record>
std::string run_steps(PcsSimulator& sim, const PcsCase& c, const RunSteps& steps, std::vector<double>& force_N,
                      const std::function<void(double, double)>& on_progress, Record&& record) {
  const int top = c.pantograph.top();
  for (long step = 1; step <= steps.total; ++step) {
    sim.advance();
    force_N.push_back(sim.contact_force_N());
    if (on_progress) on_progress(sim.time_s(), c.duration_s());
    if (!std::isfinite(sim.q()(top)) || std::abs(sim.q()(top)) > kDivergedDisplacement_m) {
      // Average acceleration (β = 1/4, γ = 1/2) is unconditionally stable for the linear chain:
      // a divergence there comes from the inputs, not from the integrator.
      const bool average_acceleration = c.newmark.beta == 0.25 && c.newmark.gamma == 0.5;
      return "the solution diverged at t = " + format_value(sim.time_s()) + " s (contact-point displacement " +
             format_value(sim.q()(top)) + " m); " +
             (average_acceleration
                  ? "Newmark average acceleration (beta = 0.25, gamma = 0.5) is stable at any step, so look at "
                    "the inputs: stiffnesses, masses, loads and the catenary k0, and reduce run.time_step_s"
                  : "reduce run.time_step_s or use run.newmark_beta = 0.25, run.newmark_gamma = 0.5 (average "
                    "acceleration, unconditionally stable)");
    }
    if (step > steps.run_in) record(sim);
  }
  return {};
}

void check_window(const PcsCase& c, std::size_t samples) {
  if (samples < 16)
    throw InputError("run.evaluation", format_value(c.evaluation_m) + " m",
                     "the evaluation window holds fewer than 16 samples; lengthen it or reduce time_step_s");
}

}  // namespace

PcsResult run_pcs(const PcsCase& c, AeroLoad& aero,
                  const std::function<void(double, double)>& on_progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  PcsSimulator sim(c, aero);
  sim.initialise();
  const RunSteps steps(c, sim);
  const double dt = steps.dt_s;
  const long total_steps = steps.total;
  const int n = c.pantograph.dof();

  PcsResult r;
  r.dt_s = dt;
  r.mass_names = c.pantograph.names;
  r.uplift_N = sim.uplift_N();
  const std::size_t m = std::size_t(std::max(0L, total_steps - steps.run_in));
  for (auto* v : {&r.time_s, &r.contact_force_N, &r.stiffness_N_per_m, &r.wire_height_m,
                  &r.contact_point_height_m, &r.in_contact})
    v->reserve(m);
  r.x_m.assign(std::size_t(n), {});
  r.v_mps = r.a_mps2 = r.aero_N = r.x_m;
  for (int i = 0; i < n; ++i)
    for (auto* v : {&r.x_m[i], &r.v_mps[i], &r.a_mps2[i], &r.aero_N[i]}) v->reserve(m);

  const int top = c.pantograph.top();
  std::vector<double> fc_all;
  fc_all.reserve(std::size_t(total_steps));
  r.failure = run_steps(sim, c, steps, fc_all, on_progress, [&](const PcsSimulator& s) {
    r.time_s.push_back(s.time_s());
    r.contact_force_N.push_back(s.contact_force_N());
    r.stiffness_N_per_m.push_back(s.stiffness_N_per_m());
    r.wire_height_m.push_back(s.wire_height_m());
    r.contact_point_height_m.push_back(s.q()(top));
    r.in_contact.push_back(s.in_contact() ? 1.0 : 0.0);
    for (int i = 0; i < n; ++i) {
      r.x_m[i].push_back(s.q()(i));
      r.v_mps[i].push_back(s.v()(i));
      r.a_mps2[i].push_back(s.a()(i));
      r.aero_N[i].push_back(s.aero_N()(i));
    }
  });
  r.steps = total_steps * c.substeps;
  if (!r.failure.empty()) {
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r.contact_force_filtered_N = r.contact_force_N;
    r.kinematics_stride = c.output_stride;
    r.lower_arm_angle_deg.assign(r.time_s.size() / std::size_t(c.output_stride) + 1, 0.0);
    r.upper_frame_angle_deg = r.lower_arm_angle_deg;
    return r;
  }
  check_window(c, r.time_s.size());

  // Kinematics: the frame pose from the mass below the pan-head (the upper frame in Table 1).
  int frame = std::max(0, top - 1);
  for (int i = 0; i < n; ++i)
    if (c.pantograph.names[std::size_t(i)] == "upper_frame") frame = i;
  FourBarKinematics kin(c.kinematics);
  FourBarPose pose = kin.working_pose();
  // Poses at the output rate: the mechanism moves below a few hertz and Newton's sines and
  // cosines at every step would cost more than the dynamics (measured: 45 % of a run).
  r.kinematics_stride = c.output_stride;
  for (std::size_t k = 0; k < r.time_s.size(); k += std::size_t(r.kinematics_stride)) {
    pose = kin.solve(r.x_m[std::size_t(frame)][k], &pose);
    r.kinematics_max_residual = std::max(r.kinematics_max_residual, pose.residual);
    r.lower_arm_angle_deg.push_back(pose.delta_rad * 180 / kPi);
    r.upper_frame_angle_deg.push_back(pose.beta_rad * 180 / kPi);
  }

  r.contact_force_filtered_N = lowpass_contact_force(fc_all, dt, c.lowpass_Hz);
  r.contact_force_filtered_N.erase(r.contact_force_filtered_N.begin(),
                                   r.contact_force_filtered_N.end() - long(r.time_s.size()));
  // The statistics read the histories in place: swapped into the record and back, because
  // copying them cost more than the statistics (12 MB, 3 ms for 10 s at Δt = 1e-4 s).
  ContactRecord rec;
  rec.dt_s = dt;
  rec.mass_names = c.pantograph.names;
  rec.kinematics_stride = r.kinematics_stride;
  auto swap_histories = [&] {
    std::swap(rec.time_s, r.time_s);
    std::swap(rec.contact_force_N, r.contact_force_N);
    std::swap(rec.contact_force_filtered_N, r.contact_force_filtered_N);
    std::swap(rec.contact_point_height_m, r.contact_point_height_m);
    std::swap(rec.x_m, r.x_m);
    std::swap(rec.a_mps2, r.a_mps2);
    std::swap(rec.aero_N, r.aero_N);
    std::swap(rec.lower_arm_angle_deg, r.lower_arm_angle_deg);
  };
  swap_histories();
  static_cast<ContactStatistics&>(r) = contact_statistics(rec, ContactSettings::of(c, sim.uplift_N()));
  swap_histories();

  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

Json pantograph_json(const PcsCase& c) {
  const LumpedPantograph& p = c.pantograph;
  Json j = {{"names", p.names}, {"masses_kg", p.mass_kg}, {"stiffness_N_per_m", p.stiffness_N_per_m},
            {"damping_Ns_per_m", p.damping_Ns_per_m}, {"static_uplift_N", 0.0}};
  auto modes_json = [&](double k_N_per_m) {
    const LumpedPantograph::Modes m = p.modes(k_N_per_m);
    Json shapes = Json::array();
    for (int i = 0; i < p.dof(); ++i) {
      std::vector<double> col(std::size_t(p.dof()));
      for (int r = 0; r < p.dof(); ++r) col[std::size_t(r)] = m.shapes(r, i);
      shapes.push_back(col);
    }
    return Json{{"contact_stiffness_N_per_m", k_N_per_m}, {"frequencies_Hz", m.frequency_Hz}, {"shapes", shapes}};
  };
  j["modes_free"] = modes_json(0);
  j["modes_on_wire"] = modes_json(c.mean_stiffness_N_per_m);
  return j;
}

PcsEvaluation PcsEvaluator::evaluate(const PcsCase& c, AeroLoad& aero) {
  const auto wall0 = std::chrono::steady_clock::now();
  PcsSimulator sim(c, aero);
  sim.initialise();
  const RunSteps steps(c, sim);
  PcsEvaluation e;
  force_N_.clear();
  force_N_.reserve(std::size_t(steps.total));
  const int top = c.pantograph.top();
  double height_min_m = std::numeric_limits<double>::infinity(), height_max_m = -height_min_m;
  std::size_t samples = 0;
  e.failure = run_steps(sim, c, steps, force_N_, {}, [&](const PcsSimulator& s) {
    height_min_m = std::min(height_min_m, s.q()(top));
    height_max_m = std::max(height_max_m, s.q()(top));
    ++samples;
  });
  e.steps = steps.total * c.substeps;
  if (e.failure.empty()) {
    check_window(c, samples);
    const double fs = 1.0 / steps.dt_s;
    if (c.lowpass_Hz >= 0.5 * fs)
      filtered_N_ = force_N_;
    else
      lowpass_zero_phase(force_N_, fs, c.lowpass_Hz, filtered_N_);
    const std::span<const double> window(force_N_.end() - long(samples), force_N_.end()),
        filtered(filtered_N_.end() - long(samples), filtered_N_.end());
    static_cast<ContactForceStatistics&>(e) = contact_force_statistics(
        window, filtered, height_min_m, height_max_m, steps.dt_s, ContactSettings::of(c, sim.uplift_N()));
  }
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return e;
}

PcsEvaluation evaluate(const PcsCase& c, AeroLoad& aero) { return PcsEvaluator().evaluate(c, aero); }

Json PcsResult::summary(const PcsCase& c) const {
  Json j;
  j["kind"] = "pcs";
  j["case"] = c.name;
  write_json(j);
  j["kinematics"] = {{"max_residual", kinematics_max_residual},
                     {"lower_arm_angle_mean_deg", mean(lower_arm_angle_deg)},
                     {"upper_frame_angle_mean_deg", mean(upper_frame_angle_deg)}};
  j["window"] = {{"start_s", time_s.front() - dt_s}, {"end_s", time_s.back()},
                 {"period_m", c.period_m}, {"run_in_m", c.run_in_m}, {"evaluation_m", c.evaluation_m},
                 {"span_m", c.wire.span_m}, {"spans", c.evaluation_m / c.wire.span_m},
                 {"start_position_m", c.start_position_m + c.run_in_m}};
  j["catenary"] = {{"k0_N_per_m", c.stiffness.k0_N_per_m},
                   {"max_stiffness_N_per_m", c.stiffness.max_over_period()},
                   {"dropper_passing_Hz", dropper_passing_Hz(c)},
                   {"span_passing_Hz", span_passing_Hz(c)},
                   {"mean_stiffness_N_per_m", c.mean_stiffness_N_per_m},
                   {"min_stiffness_N_per_m", c.stiffness.min_over_period()},
                   {"max_sag_mm", -1000 * c.wire.min_height_m()}};
  j["pantograph_model"] = pantograph_json(c);
  j["pantograph_model"]["static_uplift_N"] = uplift_N;
  j["parameters"] = Json::object();
  const double simulated = c.duration_s();
  j["timing"] = {{"wall_s", wall_s},
                 {"simulated_s", simulated},
                 {"steps", steps},
                 {"real_time_factor", simulated / std::max(wall_s, 1e-12)}};
  return j;
}

void PcsResult::write_timeseries(const std::filesystem::path& path, int stride) const {
  std::vector<std::string> names = {"time_s", "contact_force_N", "contact_force_filtered_N",
                                    "stiffness_N_per_m", "wire_height_m", "contact_point_height_m",
                                    "in_contact"};
  for (const auto& m : mass_names)
    for (const auto& q : {"x_" + m + "_m", "v_" + m + "_mps", "a_" + m + "_mps2", "aero_" + m + "_N"})
      names.push_back(q);
  names.push_back("lower_arm_angle_deg");
  names.push_back("upper_frame_angle_deg");
  CsvWriter w(path, names, {{"source", "panto pcs"}, {"sample_step_s", format_value(dt_s * stride)}});
  std::vector<double> row(names.size());
  for (std::size_t k = 0; k < time_s.size(); k += std::size_t(stride)) {
    std::size_t j = 0;
    for (const auto* v : {&time_s, &contact_force_N, &contact_force_filtered_N, &stiffness_N_per_m,
                          &wire_height_m, &contact_point_height_m, &in_contact})
      row[j++] = (*v)[k];
    for (std::size_t i = 0; i < mass_names.size(); ++i) {
      row[j++] = x_m[i][k];
      row[j++] = v_mps[i][k];
      row[j++] = a_mps2[i][k];
      row[j++] = aero_N[i][k];
    }
    const std::size_t kk = std::min(lower_arm_angle_deg.size() - 1, (k + std::size_t(kinematics_stride) / 2) / std::size_t(kinematics_stride));
    row[j++] = lower_arm_angle_deg[kk];
    row[j++] = upper_frame_angle_deg[kk];
    w.row(row);
  }
  w.close();
}

}  // namespace panto::pcs
