// The studies as regression tests (short forms where the full form is long).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "app/coupled_compare.h"
#include "app/rom_commands.h"
#include "app/run_case.h"
#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/json.h"
#include "core/units.h"
#include "pcs/aero_load.h"
#include "pcs/contact_summary.h"
#include "pcs/pcs_case.h"
#include "render/vts_reader.h"
#include "tests/app/killed_run.h"

namespace panto::app {
namespace {
namespace fs = std::filesystem;

fs::path study(const std::string& name) { return fs::path(PANTO_SOURCE_DIR) / "studies" / name / "case.toml"; }
fs::path out(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("panto_study_" + name);
  fs::remove_all(p);
  return p;
}

// Paper Table 2 (§4.2.3.1): 5 statistics × 4 pan-head masses against the paper's model
// ("sim") and Pombo & Ambrósio 2012 ("lit"). Tolerances of the project's acceptance: mean
// deviation from sim ≤ 5 %, worst single value ≤ 15 %, mean deviation from lit ≤ 10 %
// (the paper's own model is at 8.61 % from lit).
TEST(Studies, Pombo2012Table2) {
  const fs::path dir = out("table2");
  const Json j = run_case_file(study("pombo2012_table2"), dir, {.quiet = true});
  const Json& c = j["comparison"];
  EXPECT_EQ(c["sim"]["values_compared"], 20);
  EXPECT_LE(c["sim"]["mean_deviation_percent"].get<double>(), 5.0);
  EXPECT_LE(c["sim"]["max_deviation_percent"].get<double>(), 15.0);
  EXPECT_LE(c["lit"]["mean_deviation_percent"].get<double>(), 10.0);
  EXPECT_TRUE(fs::exists(dir / "comparison.csv"));
  EXPECT_TRUE(fs::exists(dir / "points" / "003" / "summary.json"));
}

// The static uplift F_up that gives the mean contact force F_t, from the model's static
// balance rather than from the chain sum of pcs::uplift_for_mean_force: the pantograph's
// stiffness matrix K with the strip pressed against the mean wire (mean stiffness k̄, mean
// height ȳ_c), loaded by the mean aero forces f̄ and F_up on the lowest mass e_0,
//   (K + k̄ e_t e_tᵀ) q = f̄ + F_up e_0 + k̄ ȳ_c e_t,   k̄ (q_t − ȳ_c) = F_t.
// q is affine in F_up, so F_up = (F_t − k̄ (q_a,t − ȳ_c)) / (k̄ q_b,t) with q_a the solution
// for F_up = 0 and q_b that for f̄ = 0, ȳ_c = 0, F_up = 1.
double uplift_from_static_balance(const pcs::PcsCase& c, const Eigen::VectorXd& mean_aero_N) {
  const int t = c.pantograph.top();
  const double k = c.mean_stiffness_N_per_m, yc = c.mean_wire_height_m;
  Eigen::MatrixXd K = c.pantograph.stiffness_matrix();
  K(t, t) += k;
  const auto lu = K.partialPivLu();
  Eigen::VectorXd rhs = mean_aero_N;
  rhs(t) += k * yc;
  const Eigen::VectorXd q_a = lu.solve(rhs);
  const Eigen::VectorXd q_b = lu.solve(Eigen::VectorXd::Unit(c.pantograph.dof(), 0));
  return (c.target_mean_force_N - k * (q_a(t) - yc)) / (k * q_b(t));
}

// Table 1 pantograph at 250 km/h: the EN 50367 checks are evaluated and the mean meets the
// target 0.00097 · 250² + 70 = 130.6 N.
// The paper's 250 km/h coupled case read as section 5 is (studies/en50367_250kmh/paper.toml):
// F_t = 70 N, the surrogate's loads calibrated to the paper's 3D values. The model rebuilds
// from calibration.toml; sigma is a prediction within the gate (15 % of the paper's 18.51 N);
// the mean and the amplitude are not (README.md says which modelling choice keeps them out).
TEST(Studies, En50367At250kmhPaperReadingPredictsSigma) {
  const fs::path dir = fs::path(PANTO_SOURCE_DIR) / "studies" / "en50367_250kmh";
  const fs::path model = out("en250_paper_model");
  rom_calibrate(dir / "calibration.toml", model, true);
  EXPECT_EQ(read_json(model / "surrogate.json"), read_json(dir / "model" / "surrogate.json"));
  const Json j = run_case_file(dir / "paper.toml", out("en250_paper"), {.quiet = true});
  EXPECT_EQ(j["uplift"]["static_uplift_N"].get<double>(), 70.0);
  EXPECT_NEAR(j["contact_force"]["std_N"].get<double>(), 18.51, 0.15 * 18.51);
  EXPECT_NEAR(j["aero"]["total_mean_N"].get<double>(), 0.01 * 0.3086, 0.01 * 55.91);
  EXPECT_EQ(j["contact_force"]["loss_of_contact_percent"].get<double>(), 0.0);
}

TEST(Studies, En50367At250kmh) {
  const Json j = run_case_file(study("en50367_250kmh"), out("en250"), {.quiet = true});
  EXPECT_NEAR(j["en50367"]["target_mean_N"].get<double>(), 130.625, 1e-9);
  EXPECT_NEAR(j["contact_force"]["mean_N"].get<double>(), 130.625, 0.01 * 130.625);
  EXPECT_TRUE(j["en50367"]["mean_ok"].get<bool>());
  EXPECT_TRUE(j["en50367"].contains("pass"));
  EXPECT_GT(j["frequencies"]["contact_force_Hz"].get<double>(), 0);
  // The uplift the run used is the one the static balance asks for with the case's mean aero
  // loads over the evaluation window (the window the mean force is judged on; strip, pan head
  // and frame lifts, pcs/simulation.cpp); two solutions of the same linear balance, so they
  // agree to rounding.
  Config config = Config::from_file(study("en50367_250kmh"));
  const pcs::PcsCase c = pcs::PcsCase::from_config(config.root(), config);
  const auto table_aero = c.aero.make(c);
  const auto frame_aero = c.make_frame_aero(*table_aero);
  const pcs::AeroLoad& aero = frame_aero ? *frame_aero : *table_aero;
  const Eigen::VectorXd mean_aero_N = aero.mean_forces(c.run_in_m / c.speed_mps(), c.duration_s(), c.pantograph.dof());
  const double uplift_N = uplift_from_static_balance(c, mean_aero_N);
  EXPECT_NEAR(j["uplift"]["static_uplift_N"].get<double>(), uplift_N, 1e-9 * c.target_mean_force_N);
  // The loads are in and they matter: their mean lifts the pantograph (Σ f̄ > 0), so the
  // uplift is well below the one without them.
  EXPECT_GT(mean_aero_N.sum(), 10.0);
  EXPECT_LT(uplift_N, uplift_from_static_balance(c, Eigen::VectorXd::Zero(c.pantograph.dof())) - 10.0);
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// Short form of studies/square_cylinder_lyn (Re 21 400, 2D SST): a coarse 64 × 48 O-grid,
// Δt = 0.05 D/U, 80 D/U with the last 40 averaged (about 5 shedding cycles). Lyn et al. 1995:
// St 0.132 ± 0.004 and Cd 2.1 (1.9–2.2); the bands Cd 1.9–2.3, St 0.125–0.145. The
// coarse grid measures Cd 2.172, St 0.1325 (the full form: 2.234, 0.1345); its bands are
// wider, Cd up to 2.4 and St down to 0.115, because five cycles in a 40 D/U window resolve
// the frequency to about ±0.01.
TEST(Studies, SquareCylinderLynShortForm) {
  const Json j = run_case_file(study("square_cylinder_lyn"), out("lyn_short"),
                               {.overrides = {"grid.cells_around=64", "grid.cells_radial=48", "solver.time_step_s=0.05",
                                              "solver.end_time_s=80", "solver.spin_up_s=40", "output.fields_every=0",
                                              "output.checkpoint_every=0"},
                                .quiet = true});
  const Json& f = j["forces"]["body"];
  EXPECT_GE(f["cd_mean"].get<double>(), 1.9);
  EXPECT_LE(f["cd_mean"].get<double>(), 2.4);
  EXPECT_GE(f["strouhal"].get<double>(), 0.115);
  EXPECT_LE(f["strouhal"].get<double>(), 0.145);
  EXPECT_GT(f["cl_rms"].get<double>(), 0.5);  // shedding has set in
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// The first 6 D/U of the Lyn square from rest (64 × 48 cells, Δt 0.02 D/U): the shear layers
// must make turbulence. Before two fixes k died around the body within a few steps and the
// flow was in effect laminar (docs/VALIDATION.md): BDF2's explicit part went negative where ω
// fell fast, the solve clipped ω to its floor, and the cross-diffusion term divided by it
// made ω 1e9–1e13; the wall cells' ω, held at 10× its sublayer value, started that fall.
// Measured: k max 0.071 m²/s² (120 × the inlet's), ω 0.37–2.0e4 1/s; before: k max 5.5e-4,
// ω 1e-10–6e9. OpenFOAM's kOmegaSST on the fine grid at 10 D/U: k 0.02–0.1 in the wake.
TEST(Studies, SstMakesTurbulenceInTheShearLayersOfAnImpulsiveStart) {
  const fs::path dir = out("lyn_start");
  run_case_file(study("square_cylinder_lyn"), dir,
                {.overrides = {"grid.cells_around=64", "grid.cells_radial=48", "solver.time_step_s=0.02",
                               "solver.end_time_s=6", "solver.spin_up_s=3", "output.fields_every=300",
                               "output.checkpoint_every=0"},
                 .quiet = true});
  const render::Block2D b = render::read_vts_block(dir / "fields" / "fields_00000300.vts");
  const auto& k = b.field("k_m2ps2").values;
  const auto& w = b.field("omega_1ps").values;
  const double k_inlet = 1.5 * std::pow(0.02 * 1.0, 2);  // I = 2 %, U = 1 m/s
  const double k_max = *std::max_element(k.begin(), k.end());
  const double w_min = *std::min_element(w.begin(), w.end()), w_max = *std::max_element(w.begin(), w.end());
  std::printf("impulsive start: k max %.3g (inlet %.3g), omega %.3g .. %.3g\n", k_max, k_inlet, w_min, w_max);
  EXPECT_GT(k_max, 20 * k_inlet);
  EXPECT_GT(w_min, 0.1);   // the free stream's ω is 0.45 1/s at the inlet
  EXPECT_LT(w_max, 1e5);  // the wall cells' 6ν/(β₁y²) is the largest: 2.0e4 1/s here
}

// Short form of studies/square_cylinder_paper (Re 3.1e5, 2D SST): 64 × 48 cells, Δt 0.044
// D/U, 160 D/U with the last 120 averaged. The full form gives Cd 2.228 against the
// experiment's 2.26 (issue tolerance 6 %); the coarse grid measures 2.121, St 0.132 (before
// the SST fixes of eaad9be, with k dead around the body: 1.99), so the short form is held to
// 10 % of 2.26 (its discretisation error) and to a shedding lift.
TEST(Studies, SquareCylinderPaperShortForm) {
  const Json j = run_case_file(study("square_cylinder_paper"), out("sq_paper_short"),
                               {.overrides = {"grid.cells_around=64", "grid.cells_radial=48", "solver.time_step_s=6e-6",
                                              "solver.end_time_s=0.0216", "solver.spin_up_s=0.0054",
                                              "output.fields_every=0", "output.checkpoint_every=0"},
                                .quiet = true});
  const Json& f = j["forces"]["body"];
  EXPECT_NEAR(f["cd_mean"].get<double>(), 2.26, 0.10 * 2.26);
  EXPECT_GT(f["cl_rms"].get<double>(), 0.5);
  EXPECT_GT(f["strouhal"].get<double>(), 0.11);
  EXPECT_LT(f["strouhal"].get<double>(), 0.16);
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// RMS over steps of the second difference F_{k+1} − 2F_k + F_{k−1} of a force column of
// timeseries/forces.csv, from t0_s on: how much the force jumps from step to step.
double second_difference_rms(const fs::path& dir, const std::string& column, double t0_s) {
  const CsvTable t = read_csv(dir / "timeseries" / "forces.csv");
  std::vector<double> F;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.column("time_s")[r] >= t0_s) F.push_back(t.column(column)[r]);
  double s = 0;
  for (std::size_t k = 1; k + 1 < F.size(); ++k) s += std::pow(F[k + 1] - 2 * F[k] + F[k - 1], 2);
  return F.size() > 2 ? std::sqrt(s / double(F.size() - 2)) : 0.0;
}

// Short form of studies/cylinder_re100_overset with the body grid heaving: a coarse composite
// (64 × 20 O-grid over a 100 × 70 background), 2 heave periods after 2 s. The prescribed
// motion must come back as the response (√2 σ of y over whole periods is the amplitude), the
// assembly must stay orphan-free while the grid moves, and the drag must be that of a
// cylinder (the full single-grid form gives Cd 1.33; this coarse grid, early in the run).
// The drag must also be smooth in time. Its physical variation (the heave's 1 Hz harmonic,
// about ±0.07 N/m) has a second difference of 0.007 N/m at this Δt (measured 0.010); the
// 2Δt oscillation that the hole pressures caused in the pressure solves' tolerance
// (docs/overset.md) gave 0.18, and the fixed body gives 1e-4.
TEST(Studies, CylinderOversetHeavingShortForm) {
  const fs::path dir = out("cyl_overset_short");
  const Json j = run_case_file(study("cylinder_re100_overset"), dir,
                               {.overrides = {"grid.cells_around=64", "grid.cells_radial=20", "grid.block[0].cells=[100, 70]",
                                              "grid.block[0].x_min_spacing_m=0.12", "grid.block[0].y_min_spacing_m=0.12",
                                              "solver.time_step_s=0.05", "solver.end_time_s=6", "solver.spin_up_s=2",
                                              "motion.type=harmonic", "motion.amplitude_m=[0.0, 0.1]", "motion.frequency_Hz=0.5"},
                                .quiet = true});
  EXPECT_EQ(j["overset"]["assemblies"].get<long>(), 121);  // the initial one and one per step
  EXPECT_GT(j["overset"]["fringe_cells"].get<int>(), 0);
  EXPECT_NEAR(j["response"]["amplitude_ratio"].get<double>(), 0.1, 0.002);
  EXPECT_NEAR(j["response"]["frequency_Hz"].get<double>(), 0.5, 0.05);
  const double cd = j["forces"]["body"]["cd_mean"].get<double>();
  EXPECT_GT(cd, 1.0);
  EXPECT_LT(cd, 2.0);
  EXPECT_LT(second_difference_rms(dir, "Fx_N_per_m", 2.0), 0.02);
}

// Short form of studies/cylinder_re185_forced: the cylinder forced to heave at A/D = 0.2 at
// Re = 185 (Guilmineau & Queutey 2002) on the coarse composite of the heaving short form, at
// f = 0.8 f_0 (8 periods, the last 4 averaged) and 1.1 f_0 (10 periods, the last 6). The wake
// must lock on to the forcing, and the forces must be those of the paper within the coarse
// grid's error: f = 0.8 f_0: Cd 1.195, Cl rms 0.080 (the inertial and the vortex lift nearly
// cancel; the fixed cylinder has 0.443); 1.1 f_0: Cd 1.420, Cl rms 0.897. This grid gave
// 1.268, 0.128 and 1.242, 0.757; the full case 1.249, 0.081 and 1.366, 0.884 (docs/VALIDATION.md).
TEST(Studies, CylinderForcedAtRe185LocksOnWithThePapersForces) {
  const std::vector<std::string> coarse = {"grid.cells_around=64", "grid.cells_radial=20", "grid.block[0].cells=[100, 70]",
                                           "grid.block[0].x_min_spacing_m=0.12", "grid.block[0].y_min_spacing_m=0.12",
                                           "solver.time_step_s=0.05"};
  struct Case {
    double f_Hz, end_s, spin_s, cd, cd_tol, cl_lo, cl_hi;
  };
  for (const Case& k : {Case{0.156, 51.3, 25.65, 1.195, 0.10, 0.0, 0.2}, Case{0.2145, 46.62, 18.65, 1.420, 0.15, 0.72, 1.08}}) {
    std::vector<std::string> o = coarse;
    o.push_back("motion.frequency_Hz=" + std::to_string(k.f_Hz));
    o.push_back("solver.end_time_s=" + std::to_string(k.end_s));
    o.push_back("solver.spin_up_s=" + std::to_string(k.spin_s));
    const Json j = run_case_file(study("cylinder_re185_forced"), out("re185_forced"), {.overrides = o, .quiet = true});
    const Json& f = j["forces_total"];
    std::printf("Re 185, f = %.4f Hz: Cd %.3f, Cl rms %.3f, lift at %.4f Hz, phase %.0f deg\n", k.f_Hz,
                f["cd_mean"].get<double>(), f["cl_rms"].get<double>(), f["shedding_frequency_Hz"].get<double>(),
                j["response"]["lift_phase_deg"].get<double>());
    EXPECT_NEAR(f["shedding_frequency_Hz"].get<double>(), k.f_Hz, 0.03 * k.f_Hz);  // locked on
    EXPECT_NEAR(f["cd_mean"].get<double>(), k.cd, k.cd_tol * k.cd);
    EXPECT_GT(f["cl_rms"].get<double>(), k.cl_lo);
    EXPECT_LT(f["cl_rms"].get<double>(), k.cl_hi);
    EXPECT_GE(j["response"]["periods"].get<int>(), 4);
  }
}

// A motion table replays a run's motion.csv as forced motion (motion.type = "table"): the
// heaving short form above, replayed from its own motion.csv, gives the same forces to 1e-3
// (measured: at most 4e-4 at one step, 6e-6 at the end; the sample positions differ from the
// harmonic's in the last bit, and the overset stencils and the pressure solves' stopping
// amplify that for a few steps; a table without the t = 0 row is 2e-3 off from the first step),
// so a free (coupled) response can be re-run as a forced one and its forces compared. A table that
// ends before solver.end_time_s is refused, naming the key.
TEST(Studies, MotionTableReplaysARunsMotion) {
  const std::vector<std::string> coarse = {"grid.cells_around=64", "grid.cells_radial=20", "grid.block[0].cells=[100, 70]",
                                           "grid.block[0].x_min_spacing_m=0.12", "grid.block[0].y_min_spacing_m=0.12",
                                           "solver.time_step_s=0.05", "solver.end_time_s=3", "solver.spin_up_s=1"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), coarse.begin(), coarse.end());
    return more;
  };
  const fs::path a = out("motion_table_source"), b = out("motion_table_replay");
  run_case_file(study("cylinder_re100_overset"), a,
                {.overrides = with({"motion.type=harmonic", "motion.amplitude_m=[0.0, 0.1]", "motion.frequency_Hz=0.5"}), .quiet = true});
  // motion.csv starts at the first step; the harmonic motion starts at y = 0 with v = Aω, so
  // the table gets that t = 0 row (a run from rest, as a coupled one, replays as it is)
  CsvTable t = read_csv(a / "timeseries" / "motion.csv");
  for (std::size_t k = 0; k < t.names.size(); ++k)
    t.columns[k].insert(t.columns[k].begin(), t.names[k] == "v_mps" ? 0.1 * 2 * kPi * 0.5 : 0.0);
  const fs::path file = fs::temp_directory_path() / "panto_study_motion_table.csv";
  write_csv(file, t);
  const std::string table = "motion.file=" + file.string();
  const Json j = run_case_file(study("cylinder_re100_overset"), b, {.overrides = with({"motion.type=table", table}), .quiet = true});
  EXPECT_NEAR(j["response"]["amplitude_ratio"].get<double>(), 0.1, 0.002);
  const CsvTable fa = read_csv(a / "timeseries" / "forces.csv"), fb = read_csv(b / "timeseries" / "forces.csv");
  ASSERT_EQ(fa.rows(), fb.rows());
  for (const char* col : {"Fx_N_per_m", "Fy_N_per_m"})
    for (std::size_t i = 0; i < fa.rows(); ++i)
      ASSERT_NEAR(fb.column(col)[i], fa.column(col)[i], 1e-3 * (1 + std::abs(fa.column(col)[i]))) << col << " row " << i;
  try {
    run_case_file(study("cylinder_re100_overset"), out("motion_table_short"),
                  {.overrides = with({"motion.type=table", table, "solver.end_time_s=4"}), .quiet = true});
    FAIL() << "a table ending at 3 s must not drive a run to 4 s";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.end_time_s"), std::string::npos) << e.what();
  }
  try {
    run_case_file(study("cylinder_re100_overset"), out("motion_table_missing"),
                  {.overrides = with({"motion.type=table", "motion.file=no_such_motion.csv"}), .quiet = true});
    FAIL() << "a missing table must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.file"), std::string::npos) << e.what();
  }
}

// The Chang cylinder's grids coarsened for the short forms (48 × 32 body grid, 70² background,
// Δt 0.005 s, no field output), then `more`.
std::vector<std::string> coarse_chang(std::vector<std::string> more) {
  std::vector<std::string> o = {"grid.cells_around=48", "grid.cells_radial=32", "grid.block[0].cells=[70, 70]",
                                "grid.block[0].x_min_spacing_m=0.03", "grid.block[0].y_min_spacing_m=0.03",
                                "solver.time_step_s=0.005", "output.fields_every=0"};
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

// Short form of studies/viv_cylinder_chang (the coupled VIV case) on coarse grids: the body is
// held for motion.start_s, then the spring and the flow are sub-iterated to the coupling
// tolerance (Aitken). The structure must start at rest where it was held, every committed step
// must meet the interface tolerance or stop at max_iterations, and the response keys appear.
TEST(Studies, VivCylinderChangShortForm) {
  const fs::path dir = out("viv_chang_short");
  const Json j = run_case_file(study("viv_cylinder_chang"), dir,
                               {.overrides = coarse_chang({"solver.end_time_s=1.0", "solver.spin_up_s=0.6", "motion.start_s=0.5",
                                                           "structure.initial_velocity_mps=[0.0, 0.0]"}),
                                .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  const CsvTable m = read_csv(dir / "timeseries" / "motion.csv");
  ASSERT_GT(m.rows(), 50u);
  EXPECT_NEAR(m.column("time_s")[0], 0.505, 1e-9);  // the first coupled step
  EXPECT_LT(std::abs(m.column("y_m")[0]), 1e-4);     // from rest at the held position
  int at_limit = 0;
  for (std::size_t r = 0; r < m.rows(); ++r) {
    EXPECT_GE(m.column("coupling_iterations")[r], 1);
    EXPECT_LE(m.column("coupling_iterations")[r], 6);  // coupling.max_iterations
    at_limit += m.column("coupling_iterations")[r] == 6;
  }
  EXPECT_LT(at_limit, int(m.rows()) / 10);
  EXPECT_GT(j["response"]["amplitude_ratio"].get<double>(), 0.0);
  EXPECT_NEAR(j["response"]["natural_frequency_Hz"].get<double>(), 1.12, 0.01);  // in water, C_a = 1
  EXPECT_GE(j["response"]["coupling_iterations_per_step"].get<double>(), 1.0);
}

// A coupled overset run continued from a checkpoint after the coupling started ends in
// exactly the state of the uninterrupted run: the structure's motion, forces and Aitken ω are
// checkpointed with the flow, the time series keep their earlier rows, and the summary's
// response covers the whole run. The pressure hierarchy is kept through assemblies that change
// no cell's type, so a step's preconditioner depends on the stand-in of an earlier step: the
// checkpoint carries it. Several restart points, so that some fall where it is kept.
std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Runs `file` with `o` into `name`_a, then continues it from each step of `from` in a run
// directory of its own (with a's time series copied, including the rows past the checkpoint,
// which must go): the checkpoint at `last` and the time series `files` must be the
// uninterrupted run's byte for byte. Returns (a's summary, each restart's summary).
std::pair<Json, std::vector<Json>> expect_restarts_bit_identical(const fs::path& file, const std::vector<std::string>& o,
                                                                 const std::string& name, const std::string& last,
                                                                 const std::vector<std::string>& from,
                                                                 const std::vector<std::string>& files) {
  const fs::path a = out(name + "_a");
  const Json ja = run_case_file(file, a, {.overrides = o, .quiet = true});
  EXPECT_EQ(ja["status"], "ok");
  const std::string sa = file_bytes(a / "checkpoint" / ("state_" + last + ".bin"));
  EXPECT_FALSE(sa.empty());
  std::vector<Json> jb;
  for (const std::string& step : from) {
    SCOPED_TRACE("restart from step " + step);
    const fs::path b = out(name + "_b" + step);
    fs::create_directories(b / "checkpoint");
    const std::string cp = "state_" + step + ".bin";
    fs::copy_file(a / "checkpoint" / cp, b / "checkpoint" / cp);
    fs::copy(a / "timeseries", b / "timeseries");
    // as a run killed between two flushes leaves them: half a row without its newline
    for (const std::string& f : files) std::ofstream(b / "timeseries" / f, std::ios::app) << "0.123,4.5";
    std::vector<std::string> ob = o;
    ob.push_back("output.restart=\"latest\"");
    jb.push_back(run_case_file(file, b, {.overrides = ob, .quiet = true}));
    EXPECT_EQ(jb.back()["status"], "ok");
    EXPECT_TRUE(sa == file_bytes(b / "checkpoint" / ("state_" + last + ".bin"))) << "restarted state differs";
    for (const std::string& f : files)
      EXPECT_TRUE(file_bytes(a / "timeseries" / f) == file_bytes(b / "timeseries" / f)) << f;
  }
  return {ja, jb};
}

TEST(Studies, VivCylinderChangRestartContinuesBitIdentically) {
  const std::vector<std::string> o = coarse_chang({"solver.end_time_s=0.4", "solver.spin_up_s=0.1",
                                                   "motion.start_s=0.1", "output.checkpoint_every=10",
                                                   "output.keep_checkpoints=10"});
  const auto [ja, jbs] =
      expect_restarts_bit_identical(study("viv_cylinder_chang"), o, "viv_restart", "00000080",
                                    {"00000030", "00000040", "00000050", "00000060"},
                                    {"motion.csv", "forces.csv", "overset.csv"});
  EXPECT_LT(ja["overset"]["pressure_hierarchy_setups"].get<long>(), ja["overset"]["assemblies"].get<long>() / 2);
  for (const Json& jb : jbs) {
    EXPECT_EQ(ja["response"]["amplitude_ratio"].get<double>(), jb["response"]["amplitude_ratio"].get<double>());
    EXPECT_EQ(ja["response"]["coupling_iterations_per_step"].get<double>(),
              jb["response"]["coupling_iterations_per_step"].get<double>());
    EXPECT_EQ(ja["forces"]["body"]["cl_rms"].get<double>(), jb["forces"]["body"]["cl_rms"].get<double>());
  }
}

// A pantograph-coupled run continued from a checkpoint ends in exactly the state of the
// uninterrupted run: before the coupling starts (the hold's force sums are checkpointed), and
// after it (the pcs model's state: Newmark, catenary, contact, the load's own state, the frame
// pose, and the grids' origin). The coupling starts at step 20 (motion.start_s = 1 s).
TEST(Studies, PantographCoupledRestartContinuesBitIdentically) {
  const std::vector<std::string> o = {"solver.end_time_s=2.0", "solver.spin_up_s=1.0", "output.checkpoint_every=5",
                                      "output.keep_checkpoints=20"};
  const auto [ja, jbs] = expect_restarts_bit_identical(
      fs::path(PANTO_SOURCE_DIR) / "tests/data/pantograph_overset.toml", o, "pantograph_restart", "00000040",
      {"00000015", "00000020", "00000025", "00000035"}, {"motion.csv", "forces.csv", "overset.csv", "pantograph.csv"});
  for (const Json& jb : jbs) {
    for (const char* key : {"mean_N", "std_N", "max_N"}) {
      EXPECT_EQ(ja["contact_force"][key].get<double>(), jb["contact_force"][key].get<double>()) << key;
      EXPECT_EQ(ja["contact_force_filtered"][key].get<double>(), jb["contact_force_filtered"][key].get<double>()) << key;
    }
    EXPECT_EQ(ja["pantograph"]["gap_mean_m"].get<double>(), jb["pantograph"]["gap_mean_m"].get<double>());
  }
}

// Short form of studies/panhead_450_forced: 20 steps of the pan-head section with the strip
// and the support each on its own table, read from 30 ms on (motion.component[].time_offset_s),
// where both heave. The strip follows its 250 Hz table, the support its 160 Hz one, and the
// composite raster of a step (the default window and spacing) is a tenth of the cell snapshot
// of the same step or less.
// A coupled run killed (test-only fault switches, hifi/run/checkpoint.h) at each of `kills` — after
// a step before its first checkpoint, after one between two, midway through writing one —
// continues with the same command and output.restart=latest to the uninterrupted run's `files`,
// byte for byte: its structure's state comes from the checkpoint.
void expect_kills_continue(const fs::path& case_file, const std::vector<std::string>& o, const std::string& name,
                           const std::vector<std::pair<const char*, const char*>>& kills,
                           const std::vector<std::string>& files) {
  const fs::path a = out(name + "_reference");
  run_case_file(case_file, a, {.overrides = o, .quiet = true});
  for (const auto& [variable, value] : kills) {
    SCOPED_TRACE(std::string(variable) + "=" + value);
    const fs::path b = out(name + "_killed_" + value);
    const auto run = [&] { run_case_file(case_file, b, {.overrides = o, .quiet = true}); };
    ASSERT_EQ(testing::run_killed(run, variable, value), 137) << "the fault did not stop the run";
    std::vector<std::string> restart = o;
    restart.push_back("output.restart=latest");
    run_case_file(case_file, b, {.overrides = restart, .quiet = true});
    for (const auto& f : files) {
      std::ifstream ia(a / "timeseries" / f), ib(b / "timeseries" / f);
      const std::string sa((std::istreambuf_iterator<char>(ia)), {}), sb((std::istreambuf_iterator<char>(ib)), {});
      EXPECT_TRUE(!sa.empty() && sa == sb) << f;
    }
  }
}

TEST(Studies, PantographCoupledRunKilledAnywhereContinues) {
  expect_kills_continue(fs::path(PANTO_SOURCE_DIR) / "tests/data/pantograph_overset.toml",
                        {"solver.end_time_s=2.0", "solver.spin_up_s=1.0", "output.checkpoint_every=10"}, "pantograph_kill",
                        {{"PANTO_FAULT_KILL_AFTER_STEP", "7"},
                         {"PANTO_FAULT_KILL_AFTER_STEP", "22"},
                         {"PANTO_FAULT_KILL_IN_CHECKPOINT", "30"}},
                        {"forces.csv", "motion.csv", "pantograph.csv"});
}

// The same for the spring-coupled (VIV) overset run.
TEST(Studies, SpringCoupledRunKilledAnywhereContinues) {
  expect_kills_continue(study("viv_cylinder_chang"),
                        coarse_chang({"solver.end_time_s=0.4", "solver.spin_up_s=0.1", "motion.start_s=0.1",
                                      "output.checkpoint_every=20"}),
                        "viv_kill",
                        {{"PANTO_FAULT_KILL_AFTER_STEP", "5"},
                         {"PANTO_FAULT_KILL_AFTER_STEP", "50"},
                         {"PANTO_FAULT_KILL_IN_CHECKPOINT", "60"}},
                        {"forces.csv", "motion.csv", "overset.csv"});
}

TEST(Studies, PanHeadForcedShortForm) {
  const fs::path dir = out("panhead_forced_short");
  const Json j = run_case_file(study("panhead_450_forced"), dir,
                               {.overrides = {"solver.end_time_s=0.00016", "solver.spin_up_s=0.00008",
                                              "motion.component[0].time_offset_s=0.03",
                                              "motion.component[1].time_offset_s=0.03", "output.fields_every=0",
                                              "output.snapshots_every=20", "output.sampled_every=20"},
                                .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  const CsvTable m = read_csv(dir / "timeseries" / "motion.csv");
  ASSERT_EQ(m.rows(), 20u);
  for (std::size_t r = 0; r < m.rows(); ++r) {
    const double t = m.column("time_s")[r] + 0.03 - 0.024;  // past the hold and the 2 ms ramp
    // the tables sample the sines every 40 µs: linear interpolation is within A ω² h² / 8
    EXPECT_NEAR(m.column("y_strip_m")[r], 1e-3 * std::sin(2 * kPi * 250 * t), 2e-7);
    EXPECT_NEAR(m.column("y_support_m")[r], 1e-3 * std::sin(2 * kPi * 160 * t), 2e-7);
  }
  const auto raster = fs::file_size(dir / "sampled" / "sampled_00000020.vti");
  const auto snapshot = fs::file_size(dir / "snapshots" / "snapshot_00000020.npy");
  EXPECT_LE(10 * raster, snapshot) << raster << " bytes against " << snapshot;
}

// The dotted keys under `block` of a summary.
std::set<std::string> keys_under(const Json& j, const std::string& prefix) {
  std::set<std::string> out;
  if (!j.is_object()) {
    out.insert(prefix);
    return out;
  }
  for (const auto& [k, v] : j.items())
    for (const auto& s : keys_under(v, prefix + "." + k)) out.insert(s);
  return out;
}

// One result schema: a pcs run and a hifi-coupled run of the same pantograph (Table 1) write
// the same contact keys (pcs/contact_summary.h), per-mass keys named after its masses.
TEST(Studies, PcsAndHifiCoupledRunsShareTheContactSchema) {
  const Json pcs = run_case_file(study("en50367_250kmh"), out("schema_pcs"), {.quiet = true});
  const Json cfd = run_case_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/pantograph_overset.toml", out("schema_cfd"),
                                 {.quiet = true});
  for (const std::string& block : pcs::contact_summary_keys()) {
    SCOPED_TRACE(block);
    ASSERT_TRUE(pcs.contains(block) && cfd.contains(block));
    EXPECT_EQ(keys_under(pcs[block], block), keys_under(cfd[block], block));
  }
  for (const char* mass : {"lower_arm", "upper_frame", "pan_head", "contact_strip"})
    EXPECT_TRUE(cfd["masses"].contains(mass)) << mass;
  EXPECT_EQ(cfd["en50367"]["judged_on"], "contact_force_filtered");
}

// studies/viv_cylinder_chang/still_water.toml on coarse grids: the cylinder heaving in still
// water. Fitting the lift to F = a y + b v + c, a = C_a ρπD²/4 ω² is the added mass (potential
// flow C_a = 1; the full form gives 0.92, this grid 0.85) and b < 0 the damping: the moving
// overset grids must put no energy into the body.
TEST(Studies, CylinderHeavingInStillWaterFeelsItsAddedMass) {
  const fs::path dir = out("still_water_short");
  const Json j = run_case_file(fs::path(PANTO_SOURCE_DIR) / "studies/viv_cylinder_chang/still_water.toml", dir,
                               {.overrides = coarse_chang({"solver.end_time_s=1.0"}),
                                .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  const CsvTable m = read_csv(dir / "timeseries" / "motion.csv");
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  double work = 0;
  for (std::size_t k = 0; k < m.rows(); ++k) {
    if (m.column("time_s")[k] < 0.2) continue;  // past the start
    const Eigen::Vector3d x(m.column("y_m")[k], m.column("v_mps")[k], 1.0);
    N += x * x.transpose();
    r += x * m.column("Fy_N_per_m")[k];
    work += m.column("Fy_N_per_m")[k] * m.column("v_mps")[k] * 0.005;
  }
  const Eigen::Vector3d abc = N.ldlt().solve(r);
  const double D = 0.0889, omega = 2 * kPi * 1.4;
  const double Ca = abc(0) / (998.0 * kPi * D * D / 4 * omega * omega);
  std::printf("still water: C_a %.3f, damping %.2f N s/m^2, work on the body %.3f J/m\n", Ca, abc(1), work);
  EXPECT_GT(Ca, 0.75);
  EXPECT_LT(Ca, 1.05);
  EXPECT_LT(abc(1), 0.0);
  EXPECT_LT(work, 0.0);
}

// Short form of studies/panhead_450_coupled: 40 steps of 8 µs, the strip and support grids
// held for 10, then moved by the pcs pantograph at 450 km/h. The chain must run on the
// product case: contact kept, the contact force near its target (266.4 N: the lifts have
// barely changed since the hold), the grids moving, the frame loads in.
TEST(Studies, PanHeadCoupledShortForm) {
  const fs::path dir = out("panhead_coupled_short");
  const Json j = run_case_file(study("panhead_450_coupled"), dir,
                               {.overrides = {"solver.end_time_s=0.00032", "solver.spin_up_s=0.00012", "motion.start_s=0.00008",
                                              "output.fields_every=0", "output.snapshots_every=0"},
                                .quiet = true});
  ASSERT_EQ(j["status"], "ok");
  const Json& p = j["pantograph"];
  EXPECT_EQ(p["samples"].get<int>(), 26);
  EXPECT_EQ(j["contact_force"]["loss_of_contact_percent"].get<double>(), 0.0);
  EXPECT_NEAR(j["contact_force"]["mean_N"].get<double>(), 0.00097 * 450 * 450 + 70, 30.0);
  EXPECT_GT(p["strip_displacement_std_m"].get<double>(), 0.0);
  EXPECT_EQ(read_csv(dir / "timeseries" / "pantograph.csv").rows(), 30u);
  // the frame's quasi-steady lift is in: the lower arm lifted, the upper frame pushed down
  EXPECT_NEAR(p["lower_arm_lift_at_rest_N"].get<double>(), 161.6, 0.5);
  EXPECT_NEAR(p["upper_frame_lift_at_rest_N"].get<double>(), -101.6, 0.5);
}

}  // namespace
}  // namespace panto::app

namespace panto::app {
namespace {

// studies/surrogate_training end to end on its committed histories: `panto rom train`
// rebuilds the shipped models (the same orders, the same held-back checks, the same POD-ARX),
// and the surrogate-coupled twin of the hifi-coupled run meets the coupled acceptance
// (`panto compare`).
TEST(Studies, SurrogateTrainingRebuildsTheShippedModelAndItsCoupledCheck) {
  const fs::path dir = fs::path(PANTO_SOURCE_DIR) / "studies" / "surrogate_training";
  const fs::path model = out("surrogate_model");
  const Json s = rom_train(dir / "surrogate.toml", model, true);
  EXPECT_LT(s["wall_s"].get<double>(), 60.0);
  const Json shipped = read_json(dir / "model" / "train_summary.json");
  for (const char* o : {"strip_lift", "support_lift"}) {
    SCOPED_TRACE(o);
    EXPECT_EQ(s["outputs"][o]["na"], shipped["outputs"][o]["na"]);
    EXPECT_EQ(s["outputs"][o]["nb"], shipped["outputs"][o]["nb"]);
    const Json& c = s["outputs"][o]["checks"][0];
    EXPECT_NEAR(c["fit_percent"].get<double>(), shipped["outputs"][o]["checks"][0]["fit_percent"].get<double>(), 0.5);
    // the stochastic part on the held-back run: σ within 12 % (the strip's is −7.6 % or −10.4 %
    // by the noise seed, docs/VALIDATION.md), shedding within 3 %
    EXPECT_NEAR(c["sigma"]["model"].get<double>() / c["sigma"]["measured"].get<double>(), 1.0, 0.12);
    EXPECT_NEAR(c["peak_Hz"]["model"].get<double>() / c["peak_Hz"]["measured"].get<double>(), 1.0, 0.03);
  }
  // the 450 km/h model with POD-ARX rebuilds too
  const Json s450 = rom_train(dir / "surrogate_450_pod.toml", out("surrogate_model_450"), true);
  const Json shipped450 = read_json(dir / "model_450" / "train_summary.json");
  EXPECT_EQ(s450["pod"]["modes_kept"], shipped450["pod"]["modes_kept"]);
  EXPECT_NEAR(s450["pod"]["field_error"].get<double>(), shipped450["pod"]["field_error"].get<double>(), 1e-6);
  // the shipped coupled case (model_450, seed 1) against the hifi-coupled run: all three
  // statistics within the acceptance; the dimensionless model misses the mean by 4.4 %
  const fs::path run = out("surrogate_coupled");
  run_case_file(dir / "coupled_450_surrogate.toml", run, {.quiet = true});
  const Json c = compare_coupled_runs(dir / "data" / "coupled_450_hifi", run, {.from_s = 0.05});
  EXPECT_TRUE(c["pass"].get<bool>()) << c["table"];
  const fs::path pooled = out("surrogate_coupled_pooled");
  run_case_file(dir / "coupled_450_surrogate.toml", pooled, {.overrides = {"aero.surrogate=model"}, .quiet = true});
  const Json d = compare_coupled_runs(dir / "data" / "coupled_450_hifi", pooled, {.from_s = 0.05});
  EXPECT_NEAR(d["statistics"]["contact_force_mean_N"]["relative_error"].get<double>(), 0.044, 0.01) << d["table"];
}

// studies/paper_450kmh_coupled: calibration.toml rebuilds the committed model, and the run
// carries the calibrated loads into the coupled pantograph and compares every §5 number.
TEST(Studies, Paper450CalibratedModelIsRebuiltAndPredicts) {
  const fs::path dir = fs::path(PANTO_SOURCE_DIR) / "studies" / "paper_450kmh_coupled";
  const fs::path model = out("paper_450_model");
  fs::remove_all(model);
  rom_calibrate(dir / "calibration.toml", model, true);
  EXPECT_EQ(read_json(model / "surrogate.json"), read_json(dir / "model" / "surrogate.json"));
  const fs::path run = out("paper_450");
  run_case_file(dir / "case.toml", run, {.overrides = {"run.evaluation=4"}, .quiet = true});
  const Json s = read_json(run / "summary.json");
  // The loads are the paper's CFD-only ones where the bodies hardly move: the strip's mean
  // and the whole pantograph's (0.01 N) within 1 % of the strip's; sigma at least the fixed body's.
  EXPECT_NEAR(s["masses"]["contact_strip"]["aero_mean_N"].get<double>(), -181.15, 0.01 * 181.15);
  EXPECT_NEAR(s["aero"]["total_mean_N"].get<double>(), 0.01, 0.01 * 181.15);
  EXPECT_GT(s["masses"]["contact_strip"]["aero_std_N"].get<double>(), 10.60);
  // F_t = 70 N with the loads on top: the mean contact force is the static uplift plus the
  // whole pantograph's lift less what the lowest spring carries (a few N)
  const double lift_N = s["aero"]["total_mean_N"].get<double>();
  EXPECT_EQ(s["uplift"]["static_uplift_N"].get<double>(), 70.0);
  EXPECT_LT(s["contact_force"]["mean_N"].get<double>(), 70.0 + lift_N);
  EXPECT_GT(s["contact_force"]["mean_N"].get<double>(), 70.0 + lift_N - 15.0);
  // every number of section 5 is in the comparison
  const Json& per = s["comparison"]["paper"]["per_statistic"];
  EXPECT_EQ(per.size(), 13u) << per.dump();
}

// Across speed: the held section at 350 km/h as a third training speed (surrogate_3speeds.toml);
// the held section at 400 km/h, never fitted, within 10 % in each body's lift mean and sigma.
TEST(Studies, SurrogateOfThreeSpeedsPredictsTheLiftAt400kmh) {
  const fs::path dir = fs::path(PANTO_SOURCE_DIR) / "studies" / "surrogate_training";
  const fs::path model = out("surrogate_model_3speeds");
  rom_train(dir / "surrogate_3speeds.toml", model, true);
  EXPECT_EQ(read_json(model / "surrogate.json")["outputs"][0]["by_speed"],
            read_json(dir / "model_3speeds" / "surrogate.json")["outputs"][0]["by_speed"]);
  const Json c = rom_check(model, dir / "surrogate_3speeds.toml", dir / "data" / "held_400", 0.027);
  for (const char* o : {"strip_lift", "support_lift"}) {
    SCOPED_TRACE(o);
    const Json& v = c["outputs"][o];
    EXPECT_NEAR(v["mean"]["model"].get<double>() / v["mean"]["measured"].get<double>(), 1.0, 0.10);
    EXPECT_NEAR(v["sigma"]["model"].get<double>() / v["sigma"]["measured"].get<double>(), 1.0, 0.10);
    EXPECT_NEAR(v["peak_Hz"]["model"].get<double>() / v["peak_Hz"]["measured"].get<double>(), 1.0, 0.03);
  }
}

}  // namespace
}  // namespace panto::app
