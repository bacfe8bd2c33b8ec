#include "hifi/run/motion_driver.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/signal.h"
#include "core/units.h"
#include "core/binary_io.h"
#include "pcs/contact_summary.h"
#include "pcs/plausibility.h"

namespace panto::hifi {

using Vec = Eigen::Vector2d;

namespace {

// Driver records start with their kind, so that a checkpoint of another case is refused.
void write_kind(std::ostream& o, const std::string& kind) { binary::write_tag(o, kind); }
void expect_kind(std::istream& i, const std::string& kind) {
  binary::expect_tag(i, kind, "the checkpoint holds the motion state of another kind");
}

std::vector<int> components_of(const FlowSystem& fs, const std::vector<std::string>& names) {
  std::vector<int> ids;
  for (const auto& n : names) ids.push_back(fs.component_of(n));
  return ids;
}

/// response.*: the amplitude √2·σ of the first moving component's y over D and its dominant
/// frequency, from the motion rows after spin-up.
Json response_of(const HifiCase& c, const Recorder& rec) {
  if (!rec.has("motion")) return nullptr;
  const TimeSeries& m = rec.series("motion");
  const std::vector<double> y = m.column_from(m.table().names.at(2), c.spin_up_s);  // y of the first
  if (y.size() <= 16) return nullptr;
  const double D = c.reference_length_m;
  const double fs = 1.0 / c.flow.dt_s;
  const double f_y = dominant_frequency_Hz(y, fs, 2.0 / (double(y.size()) / fs), 0.5 * fs);
  return Json{{"amplitude_m", std::sqrt(2.0) * std_dev(y)},
              {"amplitude_ratio", std::sqrt(2.0) * std_dev(y) / D},
              {"frequency_Hz", f_y}};
}

/// One coupled step of `structure` and the flow: sub-iterations restart the flow step from the
/// state at tⁿ, the turbulence model's time levels too: k and ω stepped once per
/// sub-iteration without being restored would shift their history by a level each time, and
/// the step would no longer be the one the converged sub-iterations solve. The pressure hierarchy is not restored: it goes from trial to trial, and a
/// checkpoint, written after the step, holds the one the next step starts with. `origin`
/// (may be empty) is subtracted from the structure's displacements to place the grids.
DriverStep coupled_flow_step(FlowSystem& fs, StructureModel& structure, AitkenRelaxation& aitken,
                             const std::vector<int>& components, const std::vector<std::string>& walls,
                             const Motions& origin, std::string& state_buffer) {
  auto from_origin = [&](Motions m) {
    for (std::size_t i = 0; i < m.size() && i < origin.size(); ++i) m[i].displacement_m -= origin[i].displacement_m;
    return m;
  };
  DriverStep out;
  std::stringstream state(std::move(state_buffer));  // last step's storage, overwritten
  if (aitken.config().max_iterations > 1) fs.save_step_start(state);
  const FlowStep flow_step = [&](const Motions& m, int k) {
    if (k > 0) fs.restore_step_start(state);
    fs.place(components, from_origin(m));
    out.flow = fs.step();
    return fs.forces(walls);
  };
  const CouplingStepSummary cs = coupled_step(structure, flow_step, aitken);
  state_buffer = std::move(state).str();
  out.moved = true;
  out.motion = from_origin(structure.motion());
  out.forces = structure.committed_forces_N_per_m();
  out.coupling_iterations = cs.iterations;
  out.interface_residual_m = cs.final_residual_m();
  return out;
}

// ---------------------------------------------------------------------------------------------

class FixedDriver final : public MotionDriver {
 public:
  std::string kind() const override { return "fixed"; }
  void start(FlowSystem& fs) override {
    if (fs.overset()) fs.place({}, {});
  }
  DriverStep step(FlowSystem& fs, Recorder&, Log&) override {
    DriverStep s;
    s.flow = fs.step();
    return s;
  }
};

// ---------------------------------------------------------------------------------------------

/// Each component on its own prescribed motion; the forces are recorded, not used.
class PrescribedDriver final : public MotionDriver {
 public:
  explicit PrescribedDriver(const HifiCase& c) : c_(c), m_(*c.motion_as<PrescribedMotionCase>()) {
    using Kind = PrescribedComponentMotion::Kind;
    for (const PrescribedComponentMotion& pc : m_.components) {
      moving_.push_back(pc.body);
      switch (pc.kind) {
        case Kind::kHarmonic: motions_.push_back(std::make_unique<HarmonicMotion>(pc.harmonic)); break;
        case Kind::kConstantVelocity:
          motions_.push_back(std::make_unique<ConstantVelocityMotion>(pc.body, pc.velocity_mps, c.flow.dt_s));
          break;
        case Kind::kTable: motions_.push_back(std::make_unique<TableMotion>(pc.table)); break;
        case Kind::kFixed: PANTO_CHECK(false, "fixed components are not driven"); break;
      }
    }
  }
  std::string kind() const override { return m_.type; }
  void start(FlowSystem& fs) override {
    components_ = components_of(fs, moving_);
    Motions now;
    for (const auto& p : motions_) now.push_back(p->motion().front());
    fs.place(components_, now);
  }
  DriverStep step(FlowSystem& fs, Recorder&, Log&) override {
    DriverStep s;
    for (const auto& p : motions_) {
      p->advance({Vec::Zero()});
      s.motion.push_back(p->trial_motion().front());
    }
    fs.place(components_, s.motion);
    s.flow = fs.step();
    s.forces = fs.forces(moving_);
    for (const auto& p : motions_) p->commit();
    s.moved = true;
    return s;
  }
  void save(std::ostream& o) const override {
    write_kind(o, "prescribed");
    binary::write(o, std::int64_t(motions_.size()));
    for (const auto& p : motions_) p->save(o);
  }
  void load(std::istream& i) override {
    expect_kind(i, "prescribed");
    std::int64_t n = 0;
    binary::read(i, n);
    if (std::size_t(n) != motions_.size())
      throw std::runtime_error("the checkpoint moves " + std::to_string(n) + " components where the case moves " +
                               std::to_string(motions_.size()));
    for (const auto& p : motions_) p->load(i);
  }
  void summarise(const FlowSystem&, const Recorder& rec, Json& j) const override {
    Json r = response_of(c_, rec);
    if (r.is_null()) return;
    // forced transverse motion y = A sin(2πft) of the first component: the lift's first
    // harmonic at f, its phase relative to y, and the energy the fluid gives the body per
    // period over ½ρU²D², C_E = π (A/D) C_L1 sin φ (positive: the flow would feed a free
    // oscillation)
    const PrescribedComponentMotion& first = m_.components.front();
    const TimeSeries& forces = rec.series("forces");
    const std::vector<double> cl = forces.column_from("Cl", c_.spin_up_s);
    const std::vector<double> t = forces.column_from("time_s", c_.spin_up_s);
    if (first.kind == PrescribedComponentMotion::Kind::kHarmonic && first.harmonic.amplitude_m.y() != 0 && cl.size() > 16) {
      const double f = first.harmonic.frequency_Hz, A = first.harmonic.amplitude_m.y(), D = c_.reference_length_m;
      const Harmonic h = first_harmonic(cl, t.front(), c_.flow.dt_s, f);
      double phase = h.phase_rad + (A < 0 ? kPi : 0.0);
      if (phase > kPi) phase -= 2 * kPi;
      r["lift_amplitude"] = h.amplitude;
      r["lift_phase_deg"] = phase * 180.0 / kPi;
      r["energy_coefficient"] = kPi * std::abs(A) / D * h.amplitude * std::sin(phase);
      r["periods"] = h.periods;
    }
    j["response"] = r;
  }

 private:
  const HifiCase& c_;
  const PrescribedMotionCase& m_;
  std::vector<std::unique_ptr<PrescribedMotion>> motions_;
  std::vector<int> components_;
};

// ---------------------------------------------------------------------------------------------

class SpringDriver final : public MotionDriver {
 public:
  explicit SpringDriver(const HifiCase& c)
      : c_(c), m_(*c.motion_as<SpringMotionCase>()), structure_(m_.structure, Vec::Zero()), aitken_(m_.coupling) {
    moving_ = {m_.body};
  }
  std::string kind() const override { return "spring"; }
  void start(FlowSystem& fs) override {
    components_ = components_of(fs, moving_);
    fs.place(components_, structure_.motion());
  }
  DriverStep step(FlowSystem& fs, Recorder&, Log&) override {
    if (fs.flow().time_s() < m_.start_s - 0.5 * c_.flow.dt_s) {  // held: the flow spins up
      DriverStep s;
      s.flow = fs.step();
      return s;
    }
    return coupled_flow_step(fs, structure_, aitken_, components_, moving_, {}, state_buffer_);
  }
  void save(std::ostream& o) const override {
    write_kind(o, "spring");
    structure_.save(o);
    aitken_.save(o);
  }
  void load(std::istream& i) override {
    expect_kind(i, "spring");
    structure_.load(i);
    aitken_.load(i);
  }
  void summarise(const FlowSystem&, const Recorder& rec, Json& j) const override {
    Json r = response_of(c_, rec);
    if (r.is_null()) return;
    const double D = c_.reference_length_m;
    const double m_a = m_.added_mass_coefficient * c_.density_kg_per_m3 * kPi * D * D / 4;
    const double fn = m_.structure.natural_frequency_Hz(1, m_a);
    const CsvTable& rows = rec.series("motion").table();
    double iterations = 0;
    for (double k : rows.column("coupling_iterations")) iterations += k;
    r["natural_frequency_Hz"] = fn;
    r["frequency_ratio"] = r["frequency_Hz"].get<double>() / fn;
    r["coupling_iterations_per_step"] = iterations / double(std::max<std::size_t>(1, rows.rows()));
    j["response"] = r;
  }

 private:
  const HifiCase& c_;
  const SpringMotionCase& m_;
  SpringMassDamper structure_;
  AitkenRelaxation aitken_;
  std::vector<int> components_;
  std::string state_buffer_;  // storage of the sub-iterations' saved flow state, kept from step to step
};

// ---------------------------------------------------------------------------------------------

class PantographDriver final : public MotionDriver {
 public:
  explicit PantographDriver(const HifiCase& c)
      : c_(c), m_(*c.motion_as<PantographMotionCase>()), hold_sum_(2, Vec::Zero()) {
    moving_ = m_.bodies;
  }
  std::string kind() const override { return "pantograph"; }
  void start(FlowSystem& fs) override {
    components_ = components_of(fs, moving_);
    // held at the reference poses; a loaded coupled state places them where it left them
    fs.place(components_, structure_ ? from_origin(structure_->motion()) : Motions(moving_.size()));
  }
  void open_series(Recorder& rec, Log&) override {
    if (structure_) open_pantograph_series(rec);
  }
  DriverStep step(FlowSystem& fs, Recorder& rec, Log& log) override {
    if (!structure_ && fs.flow().time_s() >= m_.start_s - 0.5 * c_.flow.dt_s) {
      couple();
      char line[256];
      std::snprintf(line, sizeof line, "pantograph coupled from t = %.4g s: uplift %.4g N, sectional lift %.4g / %.4g N/m",
                    fs.flow().time_s(), structure_->simulator().uplift_N(), hold_mean()[0].y(), hold_mean()[1].y());
      log.info(line);
      open_pantograph_series(rec);
    }
    if (!structure_) {  // held: the flow spins up, the second half of the hold is averaged
      DriverStep s;
      s.flow = fs.step();
      if (fs.flow().time_s() >= 0.5 * m_.start_s) {
        const SectionForces F = fs.forces(moving_);
        for (std::size_t i = 0; i < F.size(); ++i) hold_sum_[i] += F[i];
        ++hold_samples_;
      }
      return s;
    }
    DriverStep s = coupled_flow_step(fs, *structure_, *aitken_, components_, moving_, origin_, state_buffer_);
    const pcs::PcsSimulator& ps = structure_->simulator();
    const FramePose& pose = structure_->frame_pose();
    const Motions& m = s.motion;
    const double gap = m[0].displacement_m.y() - m[1].displacement_m.y();
    const double Ls = m_.spans.contact_strip_span_m * s.forces[0].y();
    const double Lh = m_.spans.pan_head_span_m * s.forces[1].y();
    std::vector<double> row{fs.flow().time_s(), ps.contact_force_N(), ps.in_contact() ? 1.0 : 0.0, ps.position_m(),
                            ps.wire_height_m(), m[0].displacement_m.y(), m[1].displacement_m.y(), gap, Ls, Lh,
                            pose.lower_arm_angle_rad, pose.upper_frame_angle_rad, ps.q()(m_.pcs.pantograph.top())};
    for (int i = 0; i < m_.pcs.pantograph.dof(); ++i)
      for (double v : {ps.q()(i), ps.v()(i), ps.a()(i), ps.aero_N()(i)}) row.push_back(v);
    rec.series("pantograph").row(row);
    return s;
  }
  void save(std::ostream& o) const override {
    write_kind(o, "pantograph");
    binary::write(o, hold_sum_);
    binary::write(o, std::int64_t(hold_samples_));
    binary::write(o, std::int64_t(structure_ ? 1 : 0));
    if (structure_) {
      structure_->save(o);
      aitken_->save(o);
    }
  }
  void load(std::istream& i) override {
    expect_kind(i, "pantograph");
    binary::read(i, hold_sum_, 2);
    std::int64_t n = 0, coupled = 0;
    binary::read(i, n);
    hold_samples_ = long(n);
    binary::read(i, coupled);
    structure_.reset();
    aitken_.reset();
    if (coupled) {
      couple();  // from the same hold, as the run that wrote the checkpoint
      structure_->load(i);
      aitken_->load(i);
    }
  }
  void summarise(const FlowSystem&, const Recorder& rec, Json& j) const override {
    if (!rec.has("pantograph")) return;
    const TimeSeries& p = rec.series("pantograph");
    const double t0 = c_.spin_up_s;
    const std::vector<double> force = p.column_from("contact_force_N", t0), gap = p.column_from("gap_m", t0),
                              strip_lift = p.column_from("lift_" + moving_[0] + "_N", t0),
                              head_lift = p.column_from("lift_" + moving_[1] + "_N", t0),
                              strip_y = p.column_from("y_" + moving_[0] + "_m", t0);
    if (force.size() > 16) {
      const double fs = 1.0 / c_.flow.dt_s, f_lo = 2.0 / (double(force.size()) / fs);
      auto minmax = [](const std::vector<double>& v) { return std::minmax_element(v.begin(), v.end()); };
      j["pantograph"] = {{"samples", force.size()},
                         {"coupling_start_s", m_.start_s},
                         {"strip_lift_mean_N", mean(strip_lift)},
                         {"strip_lift_std_N", std_dev(strip_lift)},
                         {"strip_lift_frequency_Hz", dominant_frequency_Hz(strip_lift, fs, f_lo, 0.5 * fs)},
                         {"pan_head_lift_mean_N", mean(head_lift)},
                         {"pan_head_lift_std_N", std_dev(head_lift)},
                         {"strip_displacement_std_m", std_dev(strip_y)},
                         {"gap_mean_m", mean(gap)},
                         {"gap_min_m", *minmax(gap).first},
                         {"gap_max_m", *minmax(gap).second},
                         {"contact_strip_span_m", m_.spans.contact_strip_span_m},
                         {"pan_head_span_m", m_.spans.pan_head_span_m}};
      if (structure_ && structure_->frame_lifts_at_rest_N()) {
        const Eigen::Vector2d f = *structure_->frame_lifts_at_rest_N();
        j["pantograph"]["lower_arm_lift_at_rest_N"] = f(0);
        j["pantograph"]["upper_frame_lift_at_rest_N"] = f(1);
      }
      // the contact schema every pantograph run writes (pcs/contact_summary.h), over the same
      // window; the low-pass filter runs over the whole coupled record
      const CsvTable& all = p.table();
      pcs::ContactRecord cr;
      cr.dt_s = c_.flow.dt_s;
      cr.time_s = p.column_from("time_s", t0);
      cr.contact_force_N = force;
      const std::vector<double> filtered = pcs::lowpass_contact_force(all.column("contact_force_N"), c_.flow.dt_s, m_.pcs.lowpass_Hz);
      cr.contact_force_filtered_N.assign(filtered.end() - long(force.size()), filtered.end());
      cr.contact_point_height_m = p.column_from("contact_point_height_m", t0);
      cr.mass_names = m_.pcs.pantograph.names;
      for (const auto& name : cr.mass_names) {
        cr.x_m.push_back(p.column_from("x_" + name + "_m", t0));
        cr.a_mps2.push_back(p.column_from("a_" + name + "_mps2", t0));
        cr.aero_N.push_back(p.column_from("aero_" + name + "_N", t0));
      }
      for (double a : p.column_from("lower_arm_angle_rad", t0)) cr.lower_arm_angle_deg.push_back(a * 180 / kPi);
      const pcs::ContactStatistics stats =
          pcs::contact_statistics(cr, pcs::ContactSettings::of(m_.pcs, structure_ ? structure_->simulator().uplift_N() : 0.0));
      stats.write_json(j);
      // The pcs run's plausibility warnings (pcs/plausibility.h), less the one about pcs.csv,
      // which a flow run does not write; app/run_hifi.cpp logs them.
      Json warnings = Json::array();
      for (const auto& w : pcs::case_warnings(m_.pcs))
        if (w.code != "output_sampling") warnings.push_back(w.text());
      for (const auto& w : pcs::result_warnings(m_.pcs, stats)) warnings.push_back(w.text());
      j["warnings"] = warnings;
    }
    const Json r = response_of(c_, rec);
    if (!r.is_null()) j["response"] = r;
  }

 private:
  SectionForces hold_mean() const {
    SectionForces f0(2, Vec::Zero());
    for (std::size_t i = 0; i < f0.size() && hold_samples_ > 0; ++i) f0[i] = hold_sum_[i] / double(hold_samples_);
    return f0;
  }
  // The pantograph takes over from the hold's mean forces; the grids then move by the masses'
  // displacements from where they stood when the coupling started.
  void couple() {
    structure_ = std::make_unique<PantographStructure>(m_.pcs, m_.spans, hold_mean());
    origin_ = structure_->motion();
    aitken_ = std::make_unique<AitkenRelaxation>(m_.coupling);
  }
  Motions from_origin(Motions m) const {
    for (std::size_t i = 0; i < m.size() && i < origin_.size(); ++i) m[i].displacement_m -= origin_[i].displacement_m;
    return m;
  }
  void open_pantograph_series(Recorder& rec) {
    rec.open("pantograph",
             pantograph_columns(),
             {{"y", "displacement of the grid from where it stood when the coupling started, m"},
              {"gap", "y of the contact strip minus y of the pan head: the strip-pan-head spring's stretch, m"},
              {"lift", "sectional lift times the span length (pantograph_coupling), N"},
              {"x, v, a, aero", "each lumped mass's displacement from the working position, velocity, acceleration "
                                "and aerodynamic load (the pcs model's state, as in a pcs run's pcs.csv)"}});
  }
  std::vector<std::string> pantograph_columns() const {
    std::vector<std::string> cols{"time_s", "contact_force_N", "in_contact", "position_m", "wire_height_m",
                                  "y_" + moving_[0] + "_m", "y_" + moving_[1] + "_m", "gap_m", "lift_" + moving_[0] + "_N",
                                  "lift_" + moving_[1] + "_N", "lower_arm_angle_rad", "upper_frame_angle_rad",
                                  "contact_point_height_m"};
    for (const auto& name : m_.pcs.pantograph.names)
      for (const auto& q : {"x_" + name + "_m", "v_" + name + "_mps", "a_" + name + "_mps2", "aero_" + name + "_N"})
        cols.push_back(q);
    return cols;
  }

  const HifiCase& c_;
  const PantographMotionCase& m_;
  SectionForces hold_sum_;
  long hold_samples_ = 0;
  std::unique_ptr<PantographStructure> structure_;  // from the coupling start on
  std::unique_ptr<AitkenRelaxation> aitken_;
  Motions origin_;
  std::vector<int> components_;
  std::string state_buffer_;
};

}  // namespace

std::unique_ptr<MotionDriver> make_motion_driver(const HifiCase& c) {
  if (c.motion_as<PrescribedMotionCase>()) return std::make_unique<PrescribedDriver>(c);
  if (c.motion_as<SpringMotionCase>()) return std::make_unique<SpringDriver>(c);
  if (c.motion_as<PantographMotionCase>()) return std::make_unique<PantographDriver>(c);
  return std::make_unique<FixedDriver>();
}

}  // namespace panto::hifi
