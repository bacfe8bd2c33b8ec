// The flow of a case on its grids, as the run library drives it: the mesh (moved in place
// when body grids move), the URANS solver, the SST model, and for overset grids the assembler
// and the current assembly. Motion drivers move components and step it; the recorder reads it.
#pragma once

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "hifi/run/case_grid.h"
#include "hifi/coupling/coupling.h"
#include "hifi/flow/flow_solver.h"
#include "hifi/run/hifi_case.h"
#include "hifi/overset/overset.h"
#include "hifi/flow/sst.h"

namespace panto::hifi {

class FlowSystem {
 public:
  /// The solvers on `grid` (built from `c`), initialised to the free stream.
  FlowSystem(const HifiCase& c, CaseGrid grid);
  FlowSystem(const FlowSystem&) = delete;
  FlowSystem& operator=(const FlowSystem&) = delete;

  const HifiCase& config() const { return c_; }
  const CaseGrid& grid() const { return grid_; }
  const Mesh& mesh() const { return mesh_; }
  FlowSolver& flow() { return *flow_; }
  const FlowSolver& flow() const { return *flow_; }
  SstModel* sst() { return sst_.get(); }
  const SstModel* sst() const { return sst_.get(); }
  bool overset() const { return assembler_ != nullptr; }
  const OversetAssembler* assembler() const { return assembler_.get(); }
  const OversetAssembly* assembly() const { return assembler_ ? &assembly_ : nullptr; }
  /// The overset component (1 + the index in HifiCase::bodies) of a body grid by name.
  int component_of(const std::string& body) const;
  /// Each component's pose X_WG now (index 0 the background).
  const std::vector<Eigen::Isometry2d>& poses() const { return X_WG_; }
  /// Overset: each component's wall polygons at its current pose (index 0 the background's:
  /// none), as the last assembly used them.
  const std::vector<std::vector<Polygon>>& walls_W() const { return walls_W_; }

  /// Overset: moves `components[i]` to its reference pose translated by `motion[i]` at the
  /// velocity of `motion[i]` (the other components keep their poses and are at rest), updates
  /// the wall distance and reassembles. Orphans are reported by `failure()`.
  void place(const std::vector<int>& components, const Motions& motion);
  /// One time step of the flow (and the turbulence model).
  StepReport step();
  /// The sectional force (pressure + viscous) on each named wall, N/m.
  SectionForces forces(const std::vector<std::string>& walls) const;
  Eigen::Vector2d force(const std::string& wall) const;

  /// The state a coupling sub-iteration restarts from: the flow (without its pressure
  /// hierarchy, which goes from trial to trial) and the turbulence model's time levels.
  void save_step_start(std::stringstream& state) const;
  void restore_step_start(std::stringstream& state);

  /// Why the last assembly cannot be run with ("" when it can): orphan cells.
  const std::string& failure() const { return failure_; }
  long assemblies() const { return assemblies_; }
  double assembly_s() const { return assembly_s_; }

 private:
  const HifiCase& c_;
  CaseGrid grid_;
  Mesh mesh_;  // before flow_: the solver keeps a reference to it
  std::unique_ptr<FlowSolver> flow_;
  std::unique_ptr<SstModel> sst_;
  std::unique_ptr<OversetAssembler> assembler_;
  OversetAssembly assembly_;
  std::vector<Eigen::Isometry2d> X_WG_;
  std::vector<std::vector<Polygon>> walls_W_;
  std::string failure_;
  long assemblies_ = 0;
  double assembly_s_ = 0;
};

}  // namespace panto::hifi
