// The flow solver on overset grids that move: free-stream preservation (the first test of
// any moving-overset code, HIFI_NOTES.md "How developers test overset/FSI codes").
#include <cstdio>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "core/units.h"
#include "hifi/flow/flow_solver.h"
#include "hifi/grid/grid_gen.h"
#include "hifi/overset/overset.h"
#include "hifi/flow/sst.h"
#include "test_grids.h"

namespace panto::hifi {
namespace {

using Vec = Eigen::Vector2d;

// The boundaries of a stream along +x through a background with an inlet, an outlet and slip
// sides, the overset sides of the component grids, and (`wall`) a no-slip body.
std::map<std::string, FlowBoundary> stream_boundaries(bool wall = false) {
  std::map<std::string, FlowBoundary> b = {{"inlet", {FlowBoundary::Kind::kVelocityInlet, Vec(1, 0), 0}},
                                           {"outlet", {FlowBoundary::Kind::kPressureOutlet, Vec::Zero(), 0}},
                                           {"slip", {FlowBoundary::Kind::kSlipWall, Vec::Zero(), 0}},
                                           {"overset", {FlowBoundary::Kind::kOverset, Vec::Zero(), 0}}};
  if (wall) b["wall"] = {FlowBoundary::Kind::kWall, Vec::Zero(), 0};
  return b;
}

// A 16² box grid with overset sides over a 48 × 32 background (h = 0.125 m).
CompositeMesh box_over_background() {
  const StructuredBlock bg = testing::uniform_block(-3, 3, -2, 2, 48, 32, {"inlet", "outlet", "slip", "slip"}, "bg");
  const StructuredBlock box = testing::uniform_block(-0.7, 0.7, -0.7, 0.7, 16, 16,
                                                     {"overset", "overset", "overset", "overset"}, "box");
  return composite_mesh({{bg}, {box}});
}

// Component 1 moved rigidly to X with velocity U: the mesh moved, the assembly redone from
// the last one (`assembly` empty on the first call) and both handed to the flow.
void place_component(const CompositeMesh& ref, const OversetAssembler& assembler, const Eigen::Isometry2d& X,
                     const Vec& U, const std::vector<std::vector<Polygon>>& walls, Mesh& mesh,
                     OversetAssembly& assembly, FlowSolver& flow) {
  move_component(ref.mesh, ref.block_component, 1, X, mesh);
  assembly = assembler.assemble(mesh, walls, assembly.type.empty() ? nullptr : &assembly);
  std::vector<Vec> Ug(std::size_t(mesh.n_cells), Vec::Zero());
  for (int c = 0; c < mesh.n_cells; ++c)
    if (assembler.component_of_cell(c) == 1) Ug[std::size_t(c)] = U;
  flow.set_overset(&assembly);
  flow.set_grid_velocity(std::move(Ug));
}

// The box of box_over_background() in a uniform stream along +x at 1 m/s (ν 0.01 m²/s,
// Δt 0.02 s), the box its own component: the set-up of the moving-box stream tests.
struct BoxInStream {
  static FlowSettings settings() {
    FlowSettings s;
    s.nu_m2ps = 0.01;
    s.dt_s = 0.02;
    return s;
  }
  const CompositeMesh ref = box_over_background();
  Mesh mesh = ref.mesh;
  const OversetAssembler assembler{mesh, ref.block_component, {{"background", 0}, {"box", 1}}};
  const FlowSettings s = settings();
  FlowSolver flow{mesh, s, stream_boundaries()};
  BoxInStream() { flow.initialise([](const Vec&) { return Vec(1, 0); }, [](const Vec&) { return 0.0; }); }
};

TEST(OversetFlow, UniformFlowIsPreservedWithAMovingGrid) {
  // A 16² grid with overset sides heaving through a 48 × 32 background in a uniform stream:
  // constant fields are interpolated exactly and the relative fluxes of a rigid translation
  // are divergence-free, so the stream must stay uniform to round-off.
  BoxInStream b;
  const CompositeMesh& ref = b.ref;
  const OversetAssembler& assembler = b.assembler;
  const FlowSettings& s = b.s;
  Mesh& mesh = b.mesh;
  FlowSolver& flow = b.flow;
  const double A = 0.3, omega = 2 * kPi * 0.5;  // heave amplitude, m; angular frequency, rad/s
  OversetAssembly assembly;
  double max_dev = 0;
  int fringe_min = 1 << 30;
  for (int step = 1; step <= 60; ++step) {
    const double t = step * s.dt_s;
    Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
    X.translation() = Vec(0, A * std::sin(omega * t));
    place_component(ref, assembler, X, Vec(0, A * omega * std::cos(omega * t)), {{}, {}}, mesh, assembly, flow);
    ASSERT_TRUE(assembly.orphans.empty());
    fringe_min = std::min(fringe_min, assembly.stats.n_fringe);
    const StepReport r = flow.step();
    ASSERT_TRUE(r.finite);
    for (int c = 0; c < mesh.n_cells; ++c) {
      if (assembly.type[std::size_t(c)] == CellType::hole) continue;
      max_dev = std::max({max_dev, std::abs(flow.u()[std::size_t(c)] - 1), std::abs(flow.v()[std::size_t(c)]),
                          std::abs(flow.p()[std::size_t(c)])});
    }
  }
  EXPECT_GT(fringe_min, 0);
  EXPECT_LT(max_dev, 1e-10);
}


// A cylinder of D = 1 m (the wall polygon `circle`) on a 48 × 16 O-grid to r = 1.5 D over a
// 64 × 48 background with an inlet and an outlet: the heaving-cylinder tests' composite.
const Polygon& circle_of_heaving_cylinder() {
  static const Polygon circle = Polygon::circle(0.5, Vec::Zero(), 128);
  return circle;
}
CompositeMesh heaving_cylinder_grids() {
  OGridOptions opt;
  opt.wall_patch = "wall";
  opt.farfield_patch = "overset";
  const OGrid og = o_grid(circle_of_heaving_cylinder(), 48, 16, 0.01, 1.5, opt);
  const StructuredBlock bg = testing::uniform_block(-6, 10, -6, 6, 64, 48, {"inlet", "outlet", "slip", "slip"}, "bg");
  return composite_mesh({{bg}, {og.block}});
}

// Largest |fringe mass defect| / Σ|φ| over its faces of each component, from the second of
// `steps` steps of a cylinder's O-grid heaving through a background with an inlet and an
// outlet (Re 100), and the largest continuity error over all steps.
struct DefectRun {
  double background = 0, body = 0;  // largest relative defect over the steps
  double continuity = 0;            // largest StepReport::continuity_error
};
DefectRun heaving_cylinder_defects(bool correction, int steps) {
  const Polygon& circle = circle_of_heaving_cylinder();
  const CompositeMesh ref = heaving_cylinder_grids();
  Mesh mesh = ref.mesh;
  const OversetAssembler assembler(mesh, ref.block_component, {{"background", 0}, {"body", 1}});
  FlowSettings s;
  s.nu_m2ps = 0.01;
  s.dt_s = 0.05;
  s.fringe_mass_correction = correction;
  FlowSolver flow(mesh, s, stream_boundaries(true));
  flow.initialise([](const Vec&) { return Vec(1, 0); }, [](const Vec&) { return 0.0; });
  const double A = 0.2, omega = 2 * kPi * 0.5;  // heave amplitude, m; angular frequency, rad/s
  OversetAssembly assembly;
  DefectRun out;
  for (int step = 1; step <= steps; ++step) {
    const double t = step * s.dt_s;
    Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
    X.translation() = Vec(0, A * std::sin(omega * t));
    place_component(ref, assembler, X, Vec(0, A * omega * std::cos(omega * t)), {{}, {transformed(circle, X)}}, mesh,
                    assembly, flow);
    EXPECT_TRUE(assembly.orphans.empty());
    const StepReport r = flow.step();
    EXPECT_TRUE(r.finite);
    EXPECT_EQ(r.fringe_mass_defect_m2ps.size(), 2u);
    out.continuity = std::max(out.continuity, r.continuity_error);
    // The impulsive start: the first step's pressure solve starts from nothing (its defect is
    // not a measure of the correction).
    if (step == 1) continue;
    out.background = std::max(out.background, std::abs(r.fringe_mass_defect_m2ps[0]) / r.fringe_flux_m2ps[0]);
    out.body = std::max(out.body, std::abs(r.fringe_mass_defect_m2ps[1]) / r.fringe_flux_m2ps[1]);
  }
  return out;
}

// A coupling sub-iteration repeats a step from the state saved at tⁿ (app/run_hifi.cpp): the
// repeated step must be a function of that state and the motion alone, whatever the trial
// before it did. The heaving cylinder of heaving_cylinder_defects, laminar and with SST: 6
// steps, then step 7 is first tried at another position and at rest, the state restored, and
// step 7 taken at the right one; that must equal step 7 taken directly, to the last bit. Two
// pieces of state had once been left out of save/load: the fringe mass correction's responses
// (the warm start of their solves, since replaced by the bordered solve) and ∇u, which load
// recomputed with the trial's wall velocity.
TEST(OversetFlow, ARepeatedStepFromASavedStateIsThatStep) {
  const Polygon& circle = circle_of_heaving_cylinder();
  const CompositeMesh ref = heaving_cylinder_grids();
  const double A = 0.2, omega = 2 * kPi * 0.5;
  auto run = [&](bool trial_first, bool turbulent) {
    Mesh mesh = ref.mesh;
    const OversetAssembler assembler(mesh, ref.block_component, {{"background", 0}, {"body", 1}});
    FlowSettings s;
    s.nu_m2ps = 0.001;
    s.dt_s = 0.05;
    s.extrapolate_explicit = false;  // lagged: the step takes ∇u as the last one left it
    FlowSolver flow(mesh, s, stream_boundaries(true));
    flow.initialise([](const Vec&) { return Vec(1, 0); }, [](const Vec&) { return 0.0; });
    std::unique_ptr<SstModel> sst;
    if (turbulent) {
      sst = std::make_unique<SstModel>(mesh, s.nu_m2ps, std::vector<std::string>{"wall"}, SstInlet{0.05, 0.1, 1.0});
      sst->initialise();
      flow.set_eddy_viscosity(sst->nu_t());
    }
    OversetAssembly assembly;
    auto step_to = [&](double y, double v) {
      Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
      X.translation() = Vec(0, y);
      place_component(ref, assembler, X, Vec(0, v), {{}, {transformed(circle, X)}}, mesh, assembly, flow);
      if (sst) {
        sst->update_wall_distance();
        sst->set_overset(&assembly);
      }
      flow.step();
      if (sst) sst->step(flow);
    };
    for (int step = 1; step <= 7; ++step) {
      const double t = step * s.dt_s;
      if (step == 7 && trial_first) {
        std::stringstream state;
        flow.save(state);
        if (sst) sst->save(state);
        step_to(A * std::sin(omega * t) + 0.03, 0.0);  // a trial elsewhere, at rest
        state.seekg(0);
        flow.load(state);
        if (sst) sst->load(state);
      }
      step_to(A * std::sin(omega * t), A * omega * std::cos(omega * t));
    }
    std::vector<std::vector<double>> q{flow.u(), flow.v(), flow.p()};
    if (sst) q.push_back(sst->k());
    return q;
  };
  for (bool turbulent : {false, true}) {
    const auto direct = run(false, turbulent), repeated = run(true, turbulent);
    for (std::size_t q = 0; q < direct.size(); ++q)
      for (std::size_t c = 0; c < direct[q].size(); ++c)
        ASSERT_EQ(repeated[q][c], direct[q][c]) << (turbulent ? "SST" : "laminar") << ", field " << q << ", cell " << c;
  }
}

TEST(OversetFlow, FringeMassCorrectionLeavesTheBackgroundFringeWithoutNetFlux) {
  // Without the correction the background's fringe around the holes passes a net flux, the
  // interpolation error of the receptors: measured 1e-4 to 1e-3 of Σ|φ| over its faces. The
  // correction removes it to the pressure tolerance (its defect is a row of the bordered
  // pressure system, solved to 1e-8 relative; measured 6e-12 of Σ|φ|), keeping the field
  // cells conservative. The body grid is closed (walls and fringe), so the continuity of its
  // field cells already fixes its defect to the pressure tolerance, with or without the
  // correction.
  const DefectRun off = heaving_cylinder_defects(false, 20);
  const DefectRun on = heaving_cylinder_defects(true, 20);
  std::printf("fringe defect / sum |flux|: background %.2e uncorrected, %.2e corrected; body %.2e, %.2e\n",
              off.background, on.background, off.body, on.body);
  EXPECT_GT(off.background, 1e-5);
  EXPECT_LT(on.background, 1e-9);
  EXPECT_LT(off.body, 1e-5);
  EXPECT_LT(on.body, 1e-5);
  EXPECT_LT(on.continuity, 10 * off.continuity + 1e-12);
}


TEST(OversetFlow, CourantNumberOfAMovingGridUsesTheRelativeFlux) {
  // A 16² box grid carried along by a uniform stream: relative to it the fluid is at rest, so
  // the largest Courant number is the background's, U Δt/h_bg = 1 · 0.02/0.125 = 0.16. The
  // absolute flux would give the box's U Δt/h_box = 0.02/0.0875 = 0.229.
  BoxInStream b;
  const CompositeMesh& ref = b.ref;
  const OversetAssembler& assembler = b.assembler;
  const FlowSettings& s = b.s;
  Mesh& mesh = b.mesh;
  FlowSolver& flow = b.flow;
  OversetAssembly assembly;
  for (int step = 1; step <= 10; ++step) {
    Eigen::Isometry2d X = Eigen::Isometry2d::Identity();
    X.translation() = Vec(step * s.dt_s, 0);
    place_component(ref, assembler, X, Vec(1, 0), {{}, {}}, mesh, assembly, flow);
    ASSERT_TRUE(assembly.orphans.empty());
    const StepReport r = flow.step();
    EXPECT_NEAR(r.max_courant, 0.16, 1e-10);
  }
}

}  // namespace
}  // namespace panto::hifi
