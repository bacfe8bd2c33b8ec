// The structure side of the fluid–structure coupling (paper Fig. 8; DESIGN.md "hifi solver
// notes", coupling). A `StructureModel` is advanced one CFD step at a time: it is asked for the
// motion of each moving CFD component, takes the sectional forces the flow solver integrated on
// those components, and may be asked to solve the same step again with new forces (coupling
// sub-iterations) until `commit()` makes tⁿ⁺¹ the new tⁿ. `coupled_step` is the loop of
// Dirichlet–Neumann sub-iterations with Aitken relaxation of the interface displacement
// (Küttler & Wall 2008, Comput. Mech. 43:61–72); docs/coupling.md has the equations.
//
// Frames and units: x along the track (the free stream flows +x), y vertical up; displacements
// are measured from each component's reference position (its grid pose at t = 0); forces are
// per unit span (N/m) as a 2D flow solver gives them.
#pragma once

#include <array>
#include <functional>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "core/config.h"
#include "pcs/aero_load.h"
#include "pcs/kinematics.h"
#include "pcs/newmark.h"
#include "pcs/pcs_case.h"
#include "pcs/simulation.h"

namespace panto::hifi {

/// Rigid translation of one CFD component in the x–y plane, relative to its reference position.
struct ComponentMotion {
  Eigen::Vector2d displacement_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration_mps2 = Eigen::Vector2d::Zero();
};
using Motions = std::vector<ComponentMotion>;
using SectionForces = std::vector<Eigen::Vector2d>;  ///< N/m per component, x–y

/// The structure as the coupling loop sees it. Per step: `predict()` (or a first `advance`),
/// any number of `advance(forces)` — each one solves tⁿ → tⁿ⁺¹ afresh from the state at tⁿ —
/// then `commit()`, which keeps the last `advance`.
class StructureModel {
 public:
  virtual ~StructureModel() = default;
  /// Names of the moving CFD components, in the order of the force and motion vectors.
  virtual const std::vector<std::string>& components() const = 0;
  virtual double time_s() const = 0;  ///< committed time tⁿ
  virtual double step_s() const = 0;  ///< Δt of one coupling step
  /// Solves tⁿ → tⁿ⁺¹ under the sectional forces at tⁿ⁺¹; the state at tⁿ is kept.
  virtual void advance(const SectionForces& force_N_per_m) = 0;
  /// Motion at tⁿ⁺¹ from the last `advance` (the committed motion before any).
  virtual const Motions& trial_motion() const = 0;
  /// Motion at tⁿ.
  virtual const Motions& motion() const = 0;
  /// Forces of the last committed step (the initial forces before the first).
  virtual const SectionForces& committed_forces_N_per_m() const = 0;
  /// tⁿ⁺¹ becomes tⁿ; needs an `advance` since the last commit.
  virtual void commit() = 0;
  /// The committed state at tⁿ (motion, forces, time), for checkpoints: a model built from
  /// the same settings and `load`ed continues bit-identically. A trial step is not kept.
  virtual void save(std::ostream& o) const = 0;
  /// Throws std::runtime_error for a state of another model or size.
  virtual void load(std::istream& i) = 0;

  /// First guess of the motion at tⁿ⁺¹: the step solved with the last committed forces. Being
  /// a structural state, its velocity and acceleration agree with its displacement, which
  /// keeps the relaxed iterates of `coupled_step` consistent (docs/coupling.md).
  const Motions& predict() {
    advance(committed_forces_N_per_m());
    return trial_motion();
  }
  std::size_t size() const { return components().size(); }
};

/// The interface displacement vector: (x, y) of each component in turn.
Eigen::VectorXd interface_displacement_m(const Motions& m);
/// a + ω (b − a), displacement, velocity and acceleration alike.
Motions blend(const Motions& a, const Motions& b, double omega);

// ---------------------------------------------------------------------------------------------

/// A rigid section on springs and dampers: m ẍ + c_x ẋ + k_x x = f_x, m ÿ + c_y ẏ + k_y y = f_y,
/// each direction free or held, per unit span (the 2D model of an elastically mounted cylinder,
/// e.g. Chang 2010, REFERENCE.md §2.4). Newmark-β with the force at tⁿ⁺¹; β = ¼, γ = ½ (average
/// acceleration) is second order, unconditionally stable and conserves ½mv² + ½kx² of the free
/// undamped motion. Leaves out rotation and any coupling between x and y.
struct SpringMassDamperConfig {
  std::string name = "body";         ///< the CFD component (body patch) it moves
  std::array<bool, 2> free = {false, true};  ///< x, y: free to move; a held direction stays at 0
  double mass_kg_per_m = 1.0;        ///< structural mass per unit span
  Eigen::Vector2d stiffness_N_per_m2 = Eigen::Vector2d::Zero();  ///< k_x, k_y per unit span
  Eigen::Vector2d damping_Ns_per_m2 = Eigen::Vector2d::Zero();   ///< c_x, c_y per unit span
  Eigen::Vector2d initial_displacement_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d initial_velocity_mps = Eigen::Vector2d::Zero();
  double time_step_s = 1e-3;         ///< the CFD step
  pcs::NewmarkSettings newmark;      ///< β, γ (default average acceleration)

  /// Whole-body mass, stiffness and damping spread over `length_m` of span (both directions
  /// alike), e.g. Chang 2010: 9.78 kg, 775 N/m, 3 N·s/m over 0.914 m.
  static SpringMassDamperConfig from_body(double mass_kg, double stiffness_N_per_m,
                                          double damping_Ns_per_m, double length_m);
  /// Reads `dofs` (["y"], ["x", "y"]), `mass_kg_per_m`, `stiffness_N_per_m2`, `damping_Ns_per_m2`
  /// (two numbers: x, y), `initial_displacement_m`, `initial_velocity_mps`, `name`.
  static SpringMassDamperConfig from_config(ConfigSection s, double time_step_s);
  /// Throws InputError naming the field for a non-physical value.
  void validate() const;
  /// Undamped natural frequency √(k / (m + m_a)) / 2π of direction `dof` (0: x, 1: y).
  double natural_frequency_Hz(int dof, double added_mass_kg_per_m = 0) const;
  /// ζ = c / (2 √(k (m + m_a))).
  double damping_ratio(int dof, double added_mass_kg_per_m = 0) const;
};

class SpringMassDamper final : public StructureModel {
 public:
  /// At rest in the configured initial state; the initial acceleration balances
  /// `initial_force_N_per_m` (the flow's force at t = 0).
  explicit SpringMassDamper(SpringMassDamperConfig c,
                            Eigen::Vector2d initial_force_N_per_m = Eigen::Vector2d::Zero());

  const std::vector<std::string>& components() const override { return names_; }
  double time_s() const override { return t_s_; }
  double step_s() const override { return c_.time_step_s; }
  void advance(const SectionForces& force_N_per_m) override;
  const Motions& trial_motion() const override { return trial_; }
  const Motions& motion() const override { return now_; }
  const SectionForces& committed_forces_N_per_m() const override { return force_now_; }
  void commit() override;
  void save(std::ostream& o) const override;
  void load(std::istream& i) override;

  /// ½ m |v|² + ½ (k_x x² + k_y y²) at tⁿ, J/m.
  double energy_J_per_m() const;
  const SpringMassDamperConfig& config() const { return c_; }

 private:
  SpringMassDamperConfig c_;
  std::vector<std::string> names_;
  Motions now_, trial_;
  SectionForces force_now_, force_trial_;
  double t_s_ = 0;
  bool has_trial_ = false;
};

/// A motion prescribed as a function of time, for forced-motion runs of the flow solver
/// (docs/coupling.md): the forces are recorded, not used, so the coupling loop converges in one
/// pass. Derived classes give the motion at time t; the step count gives t (no drift).
class PrescribedMotion : public StructureModel {
 public:
  PrescribedMotion(std::string name, double time_step_s);
  const std::vector<std::string>& components() const override { return names_; }
  double time_s() const override { return double(step_) * dt_s_; }
  double step_s() const override { return dt_s_; }
  void advance(const SectionForces& force_N_per_m) override;
  const Motions& trial_motion() const override { return trial_; }
  const Motions& motion() const override { return now_; }
  const SectionForces& committed_forces_N_per_m() const override { return force_now_; }
  void commit() override;
  void save(std::ostream& o) const override;
  void load(std::istream& i) override;
  /// The motion at time t.
  virtual ComponentMotion at(double t_s) const = 0;

 protected:
  /// Sets the motion at t = 0; call at the end of the derived constructor.
  void start() { now_ = trial_ = {at(0.0)}; }

 private:
  std::vector<std::string> names_;
  double dt_s_;
  long step_ = 0;
  Motions now_, trial_;
  SectionForces force_now_, force_trial_;
  bool has_trial_ = false;
};

/// A prescribed translation y(t) = A sin(2π f t + φ) in each direction.
struct HarmonicMotionConfig {
  std::string name = "body";
  Eigen::Vector2d amplitude_m = Eigen::Vector2d::Zero();  ///< A_x, A_y
  double frequency_Hz = 1.0;                               ///< f (both directions)
  Eigen::Vector2d phase_rad = Eigen::Vector2d::Zero();     ///< φ_x, φ_y
  double time_step_s = 1e-3;
  void validate() const;
};

class HarmonicMotion final : public PrescribedMotion {
 public:
  explicit HarmonicMotion(HarmonicMotionConfig c);
  ComponentMotion at(double t_s) const override;

 private:
  HarmonicMotionConfig c_;
};

/// A translation at constant velocity from the reference position, x(t) = U t.
class ConstantVelocityMotion final : public PrescribedMotion {
 public:
  ConstantVelocityMotion(std::string name, Eigen::Vector2d velocity_mps, double time_step_s);
  ComponentMotion at(double t_s) const override;

 private:
  Eigen::Vector2d U_;
};

/// A translation read from a table of samples (t, x, y and optionally u, v), e.g. the
/// motion.csv of an earlier run, to replay a free response as a forced one. Displacement and
/// velocity are interpolated linearly between samples; without velocity columns the velocity
/// is the central difference of the displacement at each sample. The acceleration is the slope
/// of the interpolated velocity. Before the first sample the first row holds; past the last
/// one `at` throws (the case reader checks end_time_s against the table).
struct TableMotionConfig {
  std::string name = "body";
  std::string source = "table";                 ///< where the samples came from, for messages
  std::vector<double> time_s;                   ///< strictly increasing, at least 2 samples
  std::vector<Eigen::Vector2d> displacement_m;  ///< per sample
  std::vector<Eigen::Vector2d> velocity_mps;    ///< per sample, or empty
  double time_step_s = 1e-3;
  void validate() const;
};

class TableMotion final : public PrescribedMotion {
 public:
  explicit TableMotion(TableMotionConfig c);
  ComponentMotion at(double t_s) const override;
  double end_s() const { return c_.time_s.back(); }

 private:
  TableMotionConfig c_;
};

// ---------------------------------------------------------------------------------------------

/// coupling.relaxation: Aitken's dynamic relaxation, or a constant one (CouplingConfig::aitken).
enum class CouplingRelaxation { kAitken, kConstant };
constexpr std::array<std::string_view, 2> enum_names(CouplingRelaxation) { return {"aitken", "constant"}; }

/// Settings of the coupling sub-iterations of one step.
struct CouplingConfig {
  int max_iterations = 20;      ///< flow solves per step; 1 = explicit (staggered) coupling
  /// Converged when ‖r‖₂ ≤ tolerance_m + relative_tolerance ‖x̃ − xⁿ‖₂ + acceleration_tolerance_mps2 Δt²/4.
  double tolerance_m = 1e-9;
  double relative_tolerance = 1e-6;
  /// The displacement error r of a step becomes an acceleration error of about 4r/Δt² (the
  /// average-acceleration rule) and, through the added mass, a force error m_a 4r/Δt²: a fixed
  /// tolerance_m lets it grow as 1/Δt², as a step-to-step oscillation of the lift (the Chang
  /// VIV in water: Cl rms 0.15, 0.41, 1.49 at Δt 0.000625, 0.0003125, 0.00015625 s, where the
  /// flow's is about 0.09). This part bounds the acceleration error at any Δt.
  double acceleration_tolerance_mps2 = 0;
  bool aitken = true;           ///< false: constant under-relaxation with initial_omega
  double initial_omega = 0.5;   ///< ω of the first sub-iteration of the first step
  /// Bound on |ω| of the first sub-iteration of later steps, which start from the previous
  /// step's last ω (Küttler & Wall 2008 §4; Kratos CoSimulation uses 0.45).
  double max_first_omega = 0.5;
  double max_omega = 2.0;       ///< bound on |ω| of every sub-iteration

  /// Reads the fields above by name from `[coupling]`.
  static CouplingConfig from_config(ConfigSection s);
  void validate() const;
};

/// Aitken's Δ² dynamic relaxation of a fixed-point iteration x ↦ x̃(x) on the interface
/// displacement (Irons & Tuck 1969; Küttler & Wall 2008):
///   r_k = x̃_k − x_k,  x_{k+1} = x_k + ω_k r_k,
///   ω_k = −ω_{k−1} r_{k−1}ᵀ (r_k − r_{k−1}) / ‖r_k − r_{k−1}‖²   (k ≥ 1),
/// ω_0 from the previous step's last ω bounded by max_first_omega (initial_omega at first).
/// For a linear map with one dominant eigenvalue λ (an added-mass problem: λ ≈ −m_a/m) the
/// secant ω → 1/(1 − λ) in one step.
class AitkenRelaxation {
 public:
  explicit AitkenRelaxation(CouplingConfig c = {});
  /// Starts the sub-iterations of a new step.
  void begin_step();
  /// Returns ω_k and sets x_next = x_k + ω_k (x̃_k − x_k).
  double relax(const Eigen::VectorXd& x, const Eigen::VectorXd& x_tilde, Eigen::VectorXd& x_next);
  int iteration() const { return k_; }
  double last_omega() const { return omega_; }
  const CouplingConfig& config() const { return c_; }
  /// What carries from step to step (the last ω), for checkpoints.
  void save(std::ostream& o) const;
  void load(std::istream& i);

 private:
  CouplingConfig c_;
  Eigen::VectorXd r_prev_;
  double omega_;
  int k_ = 0;
  bool first_step_ = true;
};

/// What the sub-iterations of one step did (STYLE.md §6: outcomes are data).
struct CouplingStepSummary {
  bool converged = false;
  int iterations = 0;               ///< flow solves this step
  std::vector<double> residual_m;   ///< interface residual ‖x̃_k − x_k‖₂ per sub-iteration
  std::vector<double> omega;        ///< ω applied after each unconverged sub-iteration
  double increment_m = 0;           ///< ‖x̃ − xⁿ‖₂ of the committed step
  std::string why;                  ///< "tolerance", "max_iterations" or "explicit"
  double final_residual_m() const { return residual_m.empty() ? 0.0 : residual_m.back(); }
};

/// The flow solver's side of a sub-iteration: given the motion of the components at tⁿ⁺¹,
/// solve the flow step tⁿ → tⁿ⁺¹ (from the flow state at tⁿ when `sub_iteration` > 0) and
/// return the sectional forces on the components at tⁿ⁺¹.
using FlowStep = std::function<SectionForces(const Motions& motion, int sub_iteration)>;

/// One coupled step: predict, then up to max_iterations of {flow(x_k) → F_k; structure(F_k) →
/// x̃_k; stop if ‖x̃_k − x_k‖ is small; x_{k+1} = x_k + ω_k (x̃_k − x_k)}, then commit the
/// structure's answer to the last forces. Not converging is reported, not thrown.
CouplingStepSummary coupled_step(StructureModel& s, const FlowStep& flow, AitkenRelaxation& aitken);

// ---------------------------------------------------------------------------------------------

/// Span lengths that turn the 2D section forces into the lumped pantograph's loads. The paper
/// gives the pantograph envelope 2.34 m × 1.94 m × 1.58 m (§2.1) but not the strip length:
///  - pan head: its lateral width, the 1.94 m of the envelope (a 1950 mm pan-head profile);
///  - contact strip: 1.2 m, a typical carbon strip on a 1950 mm pan-head (an assumption:
///    the strip runs between the horns, whose curved ends carry no strip).
constexpr double kPanHeadSpan_m = 1.94;       // paper §2.1, envelope width
constexpr double kContactStripSpan_m = 1.20;  // assumed, see above

struct PantographStructureConfig {
  double contact_strip_span_m = kContactStripSpan_m;  ///< F_L4 = f_y,strip · span
  double pan_head_span_m = kPanHeadSpan_m;            ///< F_L3 = f_y,head · span
  std::string contact_strip_mass = "contact_strip";   ///< lumped mass the strip section follows
  std::string pan_head_mass = "pan_head";             ///< lumped mass the pan-head section follows
  /// Constant loads on each lumped mass (N) added to the CFD ones, e.g. the frame lift of a
  /// 3D run; empty: none.
  std::vector<double> other_forces_N;

  static PantographStructureConfig from_config(ConfigSection s);
  /// Throws InputError unless the masses exist in `p` and the spans are > 0.
  void validate(const pcs::LumpedPantograph& p) const;
};

/// The four-bar attitude for the frame grids: angles from the horizontal (kinematics.h) and
/// their rates from J θ̇ = (0, ẏ_F).
struct FramePose {
  double lower_arm_angle_rad = 0, upper_frame_angle_rad = 0;
  double lower_arm_rate_radps = 0, upper_frame_rate_radps = 0;
  Eigen::Vector2d pan_head_pivot_m = Eigen::Vector2d::Zero();  ///< F, roof frame
  double residual = 0;
  bool converged = true;
};

/// The pcs pantograph–catenary model (PcsSimulator: Table 1 chain, catenary, contact) as a
/// StructureModel with two CFD components, "contact_strip" and "pan_head", the 2D section of
/// the paper's Fig. 13. Their lift per unit span times the span lengths loads the strip and
/// pan-head masses; the drag (x) is not applied — the lumped model is vertical — and the
/// sections move vertically only (x motion 0), with the lumped mass's displacement from the
/// working position. The lower-arm and upper-frame attitudes come from the four-bar kinematics
/// of the upper-frame mass. A coupling step is one PcsSimulator coupling step (substeps inside)
/// with the forces held over it. In uplift mode "target" the static uplift is set once, at
/// construction, from the forces given then (e.g. the mean of a CFD spin-up).
class PantographStructure final : public StructureModel {
 public:
  /// `added_load`: a load model whose forces on the masses add to the section forces' (e.g. a
  /// surrogate of the parts outside the 2D section), kept by reference; it is committed once
  /// per coupling step, never by a sub-iteration, and saved with the structure.
  PantographStructure(pcs::PcsCase c, PantographStructureConfig config = {},
                      const SectionForces& initial_force_N_per_m = {}, pcs::AeroLoad* added_load = nullptr);
  PantographStructure(const PantographStructure&) = delete;
  PantographStructure& operator=(const PantographStructure&) = delete;

  const std::vector<std::string>& components() const override { return names_; }
  double time_s() const override { return sim_.committed_time_s(); }
  double step_s() const override { return sim_.coupling_step_s(); }
  void advance(const SectionForces& force_N_per_m) override;
  const Motions& trial_motion() const override { return trial_motion_; }
  const Motions& motion() const override { return motion_; }
  const SectionForces& committed_forces_N_per_m() const override { return force_now_; }
  /// With [frame_aero]: the quasi-steady lifts of the lower arm and upper frame at rest, N.
  std::optional<Eigen::Vector2d> frame_lifts_at_rest_N() const;
  void commit() override;
  /// The committed state at tⁿ: the committed forces, the frame pose (whose angles seed the
  /// next four-bar solve) and the simulator's record (pcs::PcsSimulator::save: time, Newmark
  /// state, catenary, contact, uplift, and the load models' states). A structure built from the
  /// same case, settings and load models and `load`ed continues bit-identically.
  void save(std::ostream& o) const override;
  /// Throws std::runtime_error for a record of another structure model or another case.
  void load(std::istream& i) override;

  /// The lumped loads (N, one per mass) that sectional forces give.
  Eigen::VectorXd lumped_forces_N(const SectionForces& force_N_per_m) const;
  /// Contact force, q, v, a, catenary: the committed state at tⁿ after `commit` (as the
  /// coupling loop leaves it), the trial at tⁿ⁺¹ between `advance` and `commit`.
  const pcs::PcsSimulator& simulator() const { return sim_; }
  const FramePose& frame_pose() const { return pose_; }
  const FramePose& trial_frame_pose() const { return trial_pose_; }
  const PantographStructureConfig& config() const { return cfg_; }

 private:
  Motions motions_of(const pcs::PcsSimulator& s) const;
  FramePose pose_of(const pcs::PcsSimulator& s, const FramePose& guess) const;
  pcs::AeroLoad& unframed_load() { return with_added_ ? static_cast<pcs::AeroLoad&>(*with_added_) : aero_; }
  pcs::AeroLoad& load_model() { return frame_aero_ ? *frame_aero_ : unframed_load(); }

  // Declared before the simulator: it holds references to the case and the load.
  pcs::PcsCase case_;
  PantographStructureConfig cfg_;
  pcs::SettableAero aero_;
  std::unique_ptr<pcs::SumAero> with_added_;   ///< aero_ plus the added load model, if any
  std::unique_ptr<pcs::AeroLoad> frame_aero_;  ///< those plus the quasi-steady frame lift ([frame_aero])
  pcs::FourBarKinematics kin_;
  int strip_ = 0, head_ = 0, frame_ = 0;
  std::vector<std::string> names_{"contact_strip", "pan_head"};
  /// One simulator for the trials and the commits of a step (PcsSimulator::step_trial), so
  /// that the load model commits once per step however many sub-iterations solve it.
  pcs::PcsSimulator sim_;
  Motions motion_, trial_motion_;
  SectionForces force_now_, force_trial_;
  FramePose pose_, trial_pose_;
};

}  // namespace panto::hifi
