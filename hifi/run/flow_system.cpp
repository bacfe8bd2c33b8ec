#include "hifi/run/flow_system.h"

#include <chrono>
#include <cstdio>

#include "core/error.h"
#include "hifi/flow/forces.h"

namespace panto::hifi {

using Vec = Eigen::Vector2d;

FlowSystem::FlowSystem(const HifiCase& c, CaseGrid grid) : c_(c), grid_(std::move(grid)), mesh_(grid_.reference_mesh) {
  std::map<std::string, FlowBoundary> bcs;
  for (const auto& p : mesh_.patches) bcs[p.name] = c.boundaries.at(p.name);
  set_solver_threads(c.threads);
  flow_ = std::make_unique<FlowSolver>(mesh_, c.flow, bcs);
  if (c.sst) {
    const SstInlet inlet{c.turbulence_intensity, c.turbulence_length_scale_m, c.speed_mps};
    sst_ = std::make_unique<SstModel>(mesh_, c.nu_m2ps, grid_.walls, inlet);
  }
  flow_->initialise([&](const Vec&) { return Vec(c.speed_mps, c.start_cross_flow * c.speed_mps); },
                    [](const Vec&) { return 0.0; });
  if (sst_) {
    sst_->initialise();
    flow_->set_eddy_viscosity(sst_->nu_t());
  }
  X_WG_.assign(c.bodies.size() + 1, Eigen::Isometry2d::Identity());
  if (c.grid_type == GridType::kOverset) {
    std::vector<OversetComponent> components = {{"background", 0}};
    for (const auto& b : c.bodies) components.push_back({b.name, b.priority});
    assembler_ = std::make_unique<OversetAssembler>(mesh_, grid_.block_component, components);
  }
}

int FlowSystem::component_of(const std::string& body) const {
  for (std::size_t k = 0; k < c_.bodies.size(); ++k)
    if (c_.bodies[k].name == body) return int(k) + 1;
  throw InputError("motion.body", "\"" + body + "\"", "the name of a [[grid.component]]");
}

void FlowSystem::place(const std::vector<int>& components, const Motions& m) {
  PANTO_CHECK(assembler_ && components.size() == m.size(), "one motion per overset component placed");
  for (std::size_t i = 0; i < components.size(); ++i) {
    Eigen::Isometry2d& X = X_WG_[std::size_t(components[i])];
    X.translation() = m[i].displacement_m;
    move_component(grid_.reference_mesh, grid_.block_component, components[i], X, mesh_);
  }
  if (sst_) sst_->update_wall_distance();  // the background's distance to the moved walls
  const auto t0 = std::chrono::steady_clock::now();
  walls_W_.assign(c_.bodies.size() + 1, {});
  for (std::size_t k = 0; k < c_.bodies.size(); ++k) walls_W_[k + 1] = {transformed(c_.bodies[k].polygon, X_WG_[k + 1])};
  assembly_ = assembler_->assemble(mesh_, walls_W_, assembly_.type.empty() ? nullptr : &assembly_);
  assembly_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++assemblies_;
  failure_.clear();
  if (!assembly_.orphans.empty()) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "overset assembly: %zu orphan cells (no donor), the first at (%.4g, %.4g) m: "
                  "enlarge the overlap of the body grid and the background",
                  assembly_.orphans.size(), assembly_.orphans[0].x_m.x(), assembly_.orphans[0].x_m.y());
    failure_ = line;
  }
  std::vector<Vec> Ug(std::size_t(mesh_.n_cells), Vec::Zero());
  for (int k = 0; k < mesh_.n_cells; ++k)
    for (std::size_t i = 0; i < components.size(); ++i)
      if (assembler_->component_of_cell(k) == components[i]) Ug[std::size_t(k)] = m[i].velocity_mps;
  flow_->set_overset(&assembly_);
  flow_->set_grid_velocity(std::move(Ug));
  if (sst_) sst_->set_overset(&assembly_);
}

StepReport FlowSystem::step() {
  const StepReport r = flow_->step();
  if (sst_) sst_->step(*flow_);
  return r;
}

Eigen::Vector2d FlowSystem::force(const std::string& wall) const {
  return body_force(*flow_, wall, c_.density_kg_per_m3, c_.nu_m2ps, sst_ ? sst_->nu_t() : std::vector<double>{}).total();
}

SectionForces FlowSystem::forces(const std::vector<std::string>& walls) const {
  SectionForces F;
  for (const auto& w : walls) F.push_back(force(w));
  return F;
}

void FlowSystem::save_step_start(std::stringstream& state) const {
  flow_->save(state, /*with_preconditioner=*/false);
  if (sst_) sst_->save(state);
}

void FlowSystem::restore_step_start(std::stringstream& state) {
  state.clear();
  state.seekg(0);
  flow_->load(state);
  if (sst_) sst_->load(state);
}

}  // namespace panto::hifi
