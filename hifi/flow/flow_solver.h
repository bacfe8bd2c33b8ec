// Incompressible Navier–Stokes on a face-based mesh (mesh.h): cell-centred collocated finite
// volumes, BDF2 in time (implicit Euler on the first step), PISO pressure–velocity coupling.
//
//   ∂u/∂t + ∇·(φ u) − ∇·(ν_eff ∇u) = −∇p        (p is kinematic pressure, m²/s²)
//   ∇·u = 0
//
// Per step: the momentum matrix a_P u_P + Σ a_N u_N = b_P is assembled with the convecting
// flux extrapolated to the new time level (2φⁿ − φⁿ⁻¹, keeping second order in time; or
// lagged at φⁿ, FlowSettings::extrapolate_explicit; PIMPLE outer iterations re-assemble it
// with the latest iterate, FlowSettings::outer_correctors),
// upwind implicit convection with a deferred correction to linear-upwind or central,
// over-relaxed implicit diffusion with an explicit non-orthogonal correction. The optional
// predictor solves it with the old pressure gradient. Each PISO corrector then forms
// HbyA = (b − Σ a_N u_N)/a_P, the Rhie–Chow face flux φ* = (HbyA)_f·S_f plus the
// time-step-consistent correction (rAU_f/Δt)[(2φⁿ − ½φⁿ⁻¹) − (2uⁿ − ½uⁿ⁻¹)_f·S_f] (the
// BDF2 form of OpenFOAM's ddtCorr), solves ∇·(rAU ∇p) = ∇·φ* (rAU = V/a_P, two-point
// face gradient), and corrects φ = φ* − rAU_f ∇p·S_f (exactly conservative) and
// u = HbyA − rAU ∇p.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hifi/flow/fringe_mass_correction.h"
#include "hifi/flow/overset_pressure_hierarchy.h"
#include "hifi/grid/mesh.h"
#include "hifi/linalg/face_matrix_solve.h"
#include "hifi/linalg/pressure_solver.h"
#include "hifi/overset/overset.h"

namespace panto::hifi {

/// Boundary condition of a patch.
struct FlowBoundary {
  enum class Kind {
    kVelocityInlet,   ///< U fixed, ∂p/∂n = 0
    kPressureOutlet,  ///< p fixed, ∂U/∂n = 0
    kWall,            ///< no-slip: U = wall velocity, ∂p/∂n = 0
    kSlipWall,        ///< U·n = 0, zero shear, ∂p/∂n = 0
    kFarfield,        ///< inflow faces (U∞·n < 0) as an inlet, outflow faces as an outlet
    kOverset,         ///< outer side of an overset component grid: its cells are receptors, no flux
  };
  Kind kind = Kind::kWall;
  Eigen::Vector2d U_mps = Eigen::Vector2d::Zero();
  double p_m2ps2 = 0;
};

enum class ConvectionScheme { kUpwind, kLinearUpwind, kCentral };

struct FlowSettings {
  double nu_m2ps = 1e-5;  ///< kinematic viscosity
  double dt_s = 1e-3;
  int correctors = 2;     ///< PISO correctors per outer iteration
  /// PIMPLE outer iterations per step: each re-assembles the momentum equation with the latest
  /// flux and velocity and runs the PISO correctors again. 1 is PISO. More remove the time lag
  /// of the convecting flux and the explicit terms (the step then converges to the fully
  /// implicit BDF2 step), at the cost of that many momentum and pressure solves.
  int outer_correctors = 1;
  bool momentum_predictor = true;
  /// The convecting flux and the explicit parts of the momentum equation (deferred convection
  /// correction, non-orthogonal and transposed-stress terms) at the new level by extrapolation,
  /// 2Xⁿ − Xⁿ⁻¹ (true: second order in time), or lagged at Xⁿ as OpenFOAM's PISO has them
  /// (false: first order in the convective linearisation). The two agree where Δt resolves
  /// the flow, and part where it does not (near-wall Courant numbers of 10 and more), where
  /// neither is converged in Δt; the lagged form is the one to compare with OpenFOAM's PISO
  /// (docs/VALIDATION.md, the Lyn square and the Chang cylinder;
  /// studies/viv_cylinder_chang/README.md).
  bool extrapolate_explicit = true;
  ConvectionScheme convection = ConvectionScheme::kLinearUpwind;
  int momentum_sweeps = 50;          ///< symmetric Gauss–Seidel sweeps, at most
  double momentum_tolerance = 1e-8;  ///< relative residual of the momentum solve
  PressureSolverSettings pressure;
  double pressure_tolerance_nonfinal = 1e-3;  ///< relative tolerance of non-final correctors
  /// Overset: make the net flux through the fringe of every component grid that has receptors
  /// and an outlet vanish, by a pressure offset λ of its receptor rows (p_r − Σ w p_d = λ)
  /// chosen with one extra pressure solve per step (FlowSolver::step). Without it the
  /// background's fringe around the holes passes a net flux that the outlet takes up: a
  /// source inside the body grid's region that changes as the fringe moves.
  bool fringe_mass_correction = true;
};

struct StepReport {
  double time_s = 0;
  double max_courant = 0;       ///< over field cells, with the flux relative to the grid
  double continuity_error = 0;  ///< Σ|∇·φ| over the solved (field) cells after the last corrector, m²/s
  int pressure_iterations = 0;
  double pressure_residual = 0;      ///< relative residual of the final corrector's solve
  bool pressure_converged = true;    ///< the final corrector's solve reached its tolerance
  int momentum_sweeps = 0;
  bool finite = true;
  /// Overset, per component grid: the net flux out of its field cells through the faces to its
  /// own receptors and holes after the last corrector (the fringe mass defect), m²/s, and the
  /// sum of |φ| over those faces, m²/s. Empty without overset grids.
  std::vector<double> fringe_mass_defect_m2ps, fringe_flux_m2ps;
  /// With FlowSettings::fringe_mass_correction, per component grid: the offset λ of its
  /// receptor pressures that removed its defect in the final corrector, m²/s² (zero for
  /// components not corrected). Empty otherwise.
  std::vector<double> fringe_pressure_offset_m2ps2;
  int cells_changed_type = 0;  ///< overset: cells whose type differs from that of the previous step
};

class FlowSolver {
 public:
  FlowSolver(const Mesh& mesh, FlowSettings settings, std::map<std::string, FlowBoundary> boundaries);
  ~FlowSolver();

  /// Sets u, p and consistent face fluxes (interpolated u·S); both old levels equal.
  void initialise(const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& U,
                  const std::function<double(const Eigen::Vector2d&)>& p);
  StepReport step();

  double time_s() const { return t_; }
  const std::vector<double>& u() const { return u_; }
  const std::vector<double>& v() const { return v_; }
  const std::vector<double>& p() const { return p_; }
  const std::vector<double>& face_flux() const { return phi_; }
  /// Fluxes through the boundary faces, patch by patch in mesh order (outward positive).
  const std::vector<double>& boundary_flux() const { return bphi_; }
  /// The fluxes relative to the grid (φ − U_grid·S; zero through walls and overset sides):
  /// what transported scalars are convected with on moving grids. The grids at rest: φ itself.
  const std::vector<double>& relative_face_flux() const { return mesh_phi_.empty() ? phi_ : rel_phi_; }
  const std::vector<double>& relative_boundary_flux() const { return bmesh_phi_.empty() ? bphi_ : rel_bphi_; }
  int completed_steps() const { return steps_; }
  double dt_s() const { return s_.dt_s; }
  const Mesh& mesh() const { return mesh_; }
  /// The boundary condition of a patch; null for a patch without one.
  const FlowBoundary* boundary(const std::string& patch) const {
    const auto it = bc_.find(patch);
    return it == bc_.end() ? nullptr : &it->second;
  }
  /// Complete solver state (all time levels), for checkpoints; `load` continues bit-identically.
  /// `with_preconditioner` false leaves out the stand-in the overset pressure hierarchy is set
  /// up from (2–3 MB), and `load` then keeps the present one: the snapshot a coupling
  /// sub-iteration restarts from, where the hierarchy is carried from trial to trial.
  void save(std::ostream& out, bool with_preconditioner = true) const;
  void load(std::istream& in);
  /// Overset: the cell types and receptor stencils of the current assembly (null: none; the
  /// assembly must outlive its use). Receptor rows of the momentum and pressure equations
  /// become φ_r − Σ w φ_d = 0, holes keep their values, and cells that turn from hole or
  /// receptor into field cells get their old time levels from the present one.
  void set_overset(const OversetAssembly* assembly);
  /// How often the pressure hierarchy was set up: again only after an assembly that changed
  /// a cell's type, or that moved too many receptors' donors (set_overset).
  long overset_hierarchy_setups() const { return overset_pressure_.setups(); }
  /// Rigid translation of the grids: the grid velocity at every cell (empty: at rest). The
  /// momentum equation convects with the flux relative to the grid (ALE; volumes and face
  /// vectors do not change, so the geometric conservation law holds exactly), and walls move
  /// with their grid. The caller moves the mesh geometry itself (overset.h move_component).
  void set_grid_velocity(std::vector<Eigen::Vector2d> cell_velocity_mps);
  /// The grid velocity at a cell (zero for grids at rest).
  Eigen::Vector2d grid_velocity(int cell) const {
    return grid_velocity_.empty() ? Eigen::Vector2d::Zero() : grid_velocity_[std::size_t(cell)];
  }
  /// Extra (eddy) viscosity per cell added to ν; empty = none. Set by a turbulence model.
  void set_eddy_viscosity(const std::vector<double>& nu_t) { nu_t_ = nu_t; }
  /// Velocity gradients of the last step (per cell: du/dx, du/dy, dv/dx, dv/dy).
  const std::vector<Eigen::Matrix2d>& velocity_gradient() const { return grad_U_; }
  /// Pressure gradient of the last corrector (Gauss, per cell).
  const std::vector<Eigen::Vector2d>& pressure_gradient() const { return grad_p_; }

 private:
  struct BoundaryFace;
  void build_boundary_faces();
  void update_gradients();
  void assemble_momentum(const std::vector<double>& phi_conv);
  /// One outer iteration's momentum equation: its convecting flux and explicit terms
  /// (extrapolated or lagged on the first outer iteration, the latest iterate on the others),
  /// the assembly, and the predictor solve with the old pressure gradient.
  void predict_momentum(bool first_outer, StepReport& rep);
  /// One PISO corrector: HbyA, the Rhie–Chow flux, the pressure solve (and the fringe mass
  /// correction), and the conservative flux and velocity corrections. `final_corr`: the last
  /// corrector of the step.
  void piso_corrector(bool final_corr, bool has_fixed_p, StepReport& rep);
  /// Solves the momentum matrix for u and v together (one matrix, two right-hand sides).
  void solve_momentum(const std::vector<double>& su, const std::vector<double>& sv, int& sweeps);
  void pressure_gradient(std::vector<Eigen::Vector2d>& g);
  template <class T>
  void sum_faces(const std::vector<T>& q_face, std::vector<T>& out) const;
  double boundary_pressure(const BoundaryFace& b) const;
  Eigen::Vector2d boundary_velocity(const BoundaryFace& b, const Eigen::Vector2d& uP) const;
  void apply_overset_to_velocity();

  const Mesh& mesh_;
  FlowSettings s_;
  std::map<std::string, FlowBoundary> bc_;
  std::unique_ptr<PressureSolver> psolver_;
  double t_ = 0;
  int steps_ = 0;
  std::vector<double> u_, v_, p_, u0_, v0_, u00_, v00_;
  std::vector<double> phi_, phi0_, phi00_;  // internal faces
  std::vector<BoundaryFace> bfaces_;
  std::vector<double> bphi_, bphi0_, bphi00_;  // boundary faces
  std::vector<double> nu_t_;
  std::vector<Eigen::Matrix2d> grad_U_;
  std::vector<Eigen::Vector2d> grad_p_;
  // momentum matrix
  std::vector<double> aP_, aN_owner_, aN_neigh_;  // a_PN seen from owner row, a_NP from neighbour row
  std::vector<double> bu_, bv_;                   // sources without the pressure gradient
  CellFaces cell_faces_;
  RowPattern rows_;
  CsrMatrix M_;  // the momentum matrix in rows, gathered from aP_, aN_owner_, aN_neigh_
  // overset and moving grids
  const OversetAssembly* overset_ = nullptr;
  std::vector<Eigen::Vector2d> grid_velocity_;
  std::vector<double> mesh_phi_, bmesh_phi_;  // grid velocity · S per internal and boundary face
  std::vector<double> rel_phi_, rel_bphi_;    // φ − grid flux after the last step
  std::vector<int> receptor_of_;              // per cell: its receptor index, −1 if none
  std::vector<CellType> prev_type_;
  int changed_type_ = 0;
  FringeMassCorrection fringe_mass_;           ///< the fringe's net flux per component, and its correction
  OversetPressureHierarchy overset_pressure_;  ///< the overset pressure matrix and its multigrid hierarchy
  std::vector<Eigen::Vector2d> fu_, fv_, gu_, gv_;  // per-face and per-cell work of the face loops
  // work arrays of a step, kept to avoid allocating (and page-faulting) them every step
  std::vector<double> work_phi_conv_, work_bphi_conv_, work_rAU_, work_hu_, work_hv_, work_phi_star_, work_bphi_star_,
      work_rhs_, work_face_coef_, work_bface_coef_;
  FaceMatrix work_A_;
  CsrMatrix work_overset_m_;                  // the momentum matrix with the overset rows
  std::vector<double> work_bu_, work_bv_;     // and its right-hand sides
};

}  // namespace panto::hifi
