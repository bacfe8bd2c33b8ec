#include "fit/pod_training.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <tuple>

#include "core/config.h"
#include "core/csv.h"
#include "core/log.h"
#include "core/error.h"
#include "core/vtk.h"
#include "hifi/run/hifi_case.h"
#include "hifi/run/run.h"
#include "hifi/run/sampled_field.h"
#include "rom/pod_arx.h"
#include "tests/fit/test_systems.h"
#include "tests/rom/test_models.h"

namespace panto::fit {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_pod_training_" + name);
  fs::remove_all(dir);
  return dir;
}

// A run directory of hifi-layout frames: sampled/sampled_<step>.vti and sampled.pvd.
void write_run(const fs::path& dir, const std::vector<hifi::SampledFrame>& frames) {
  fs::create_directories(dir / "sampled");
  std::vector<std::tuple<double, std::string, int>> pvd;
  for (const auto& f : frames) {
    char name[48];
    std::snprintf(name, sizeof name, "sampled_%08ld.vti", f.step);
    hifi::write_sampled_frame(dir / "sampled" / name, f);
    pvd.emplace_back(f.time_s, name, 0);
  }
  write_pvd(dir / "sampled" / "sampled.pvd", pvd);
}

// Two fields on a 64 × 8 raster (Δx = Δy = 0.1 m) with a moving body:
//   u = U0 + A1 cos(k1 x − ω1 t),  v = A2 cos(k2 x − ω2 t) + A3 cos(k3 x) cos(ω3 t),
// k = 2π p / L with p = 2, 4, 2 (L = 6.4 m), ω = 2π q / (m Ts) with q = 1, 3, 5 over m = 16 frames.
// The body covers the right half of the raster (x ≥ 3.2 m) over two rows that move up a row per
// frame through rows 2..5, so the union of its masks is rows 2..5 of the right half. Every row's
// remaining points hold whole periods of each product of the x-patterns (frequencies p ± p' are
// even, so whole periods fit in 32 points) and the frames whole periods of each product in
// time: the travelling waves are each a pair of modes (cos, sin) of equal energy and the
// standing wave one mode, orthogonal on the active points. With w = Δx Δy and n = 384 active
// points per field, ‖cos kx‖²_w = w n / 2 = 1.92 m², and a mode's energy is its amplitude² ×
// 1.92 / 2: λ = 3.84, 3.84 (A1 = 2), 2.16, 2.16 (A2 = 1.5), 0.24 (A3 = 0.5), Σ = 12.24,
// cumulative 31.4, 62.7, 80.4, 98.0, 100 %.
struct WaveSet {
  static constexpr int nx = 64, ny = 8, m = 16;
  static constexpr double dx = 0.1, Ts = 0.01, L = 6.4, U0 = 1.5, A1 = 2.0, A2 = 1.5, A3 = 0.5;
  hifi::RasterSpec spec{0.0, L, 0.0, ny * dx, nx, ny};

  static bool in_body(int i, int j, int s) {
    const int j0 = 2 + s % 3;
    return i >= nx / 2 && j >= j0 && j < j0 + 2;
  }
  static bool swept(int i, int j) { return i >= nx / 2 && j >= 2 && j <= 5; }
  static double k(int p) { return 2 * kPi * p / L; }
  static double w(int q) { return 2 * kPi * q / (m * Ts); }
  double x(int i) const { return (i + 0.5) * dx; }

  hifi::SampledFrame frame(int s) const {
    hifi::SampledFrame f;
    f.time_s = s * Ts;
    f.step = 10 * (s + 1);
    f.spec = spec;
    f.fields = {{"u_mps", std::vector<double>(std::size_t(spec.size()))},
                {"v_mps", std::vector<double>(std::size_t(spec.size()))},
                {"p_m2ps2", std::vector<double>(std::size_t(spec.size()), 1.0)}};
    f.mask.assign(std::size_t(spec.size()), hifi::SampleMask::flow);
    const double t = f.time_s;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t p = std::size_t(spec.index(i, j));
        if (in_body(i, j, s)) {
          f.mask[p] = hifi::SampleMask::body;  // 0 there, as the sampler writes
          continue;
        }
        f.fields[0].values[p] = U0 + A1 * std::cos(k(2) * x(i) - w(1) * t);
        f.fields[1].values[p] = A2 * std::cos(k(4) * x(i) - w(3) * t) + A3 * std::cos(k(2) * x(i)) * std::cos(w(5) * t);
      }
    return f;
  }
  // The same frames in memory (no float32 rounding).
  SampledFrames in_memory() const {
    SampledFrames r;
    r.run = "waves";
    r.fields = {"u_mps", "v_mps"};
    r.raster = {nx, ny, Eigen::Vector2d(0.5 * dx, 0.5 * dx), Eigen::Vector2d(dx, dx)};
    const int n = nx * ny;
    r.snapshots.resize(2 * n, m);
    r.time_s.resize(m);
    r.masked.assign(std::size_t(2 * n), false);
    for (int s = 0; s < m; ++s) {
      const hifi::SampledFrame f = frame(s);
      r.time_s(s) = f.time_s;
      r.steps.push_back(f.step);
      for (int p = 0; p < n; ++p) {
        r.snapshots(p, s) = f.fields[0].values[std::size_t(p)];
        r.snapshots(n + p, s) = f.fields[1].values[std::size_t(p)];
        if (f.mask[std::size_t(p)] != hifi::SampleMask::flow) r.masked[std::size_t(p)] = r.masked[std::size_t(n + p)] = true;
      }
    }
    return r;
  }
  // A true mode: `pattern` of x on the active points of field `field` (0: u, 1: v), w-normalised.
  Eigen::VectorXd mode(int field, const std::function<double(double)>& pattern) const {
    const int n = nx * ny;
    Eigen::VectorXd v = Eigen::VectorXd::Zero(2 * n);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (!swept(i, j)) v(field * n + spec.index(i, j)) = pattern(x(i));
    return v / std::sqrt(dx * dx * v.squaredNorm());
  }
};

// The length of the part of `v` in the span of `modes` (w-orthonormal), relative to |v|_w = 1.
double in_span(const rom::Pod& pod, const Eigen::VectorXd& v, int first, int count) {
  const Eigen::VectorXd c = pod.modes().middleCols(first, count).transpose() * pod.weights().cwiseProduct(v);
  return c.norm();
}

TEST(PodTraining, TravellingWavesPastAMovingBodyGiveTheirModesAndEnergies) {
  const WaveSet set;
  const SampledFrames frames = set.in_memory();
  const rom::Pod pod = sampled_pod({frames});
  ASSERT_EQ(pod.modes_kept(), 5);  // the rest are round-off
  const double expected[] = {3.84, 3.84, 2.16, 2.16, 0.24};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(pod.energies()(i), expected[i], 1e-12) << i;
  EXPECT_NEAR(pod.fluctuating_energy(), 12.24, 1e-12);
  EXPECT_EQ(pod.modes_for_energy_fraction(0.90), 4);
  EXPECT_EQ(pod.modes_for_energy_fraction(0.99), 5);
  // excluded: the body's sweep (4 rows of the right half) in both fields, nothing else
  int excluded = 0;
  for (int j = 0; j < WaveSet::ny; ++j)
    for (int i = 0; i < WaveSet::nx; ++i) {
      const int p = set.spec.index(i, j);
      EXPECT_EQ(pod.weights()(p) == 0, WaveSet::swept(i, j)) << i << " " << j;
      EXPECT_EQ(pod.weights()(p), pod.weights()(WaveSet::nx * WaveSet::ny + p));
      excluded += pod.weights()(p) == 0;
    }
  EXPECT_EQ(excluded, 4 * 32);
  EXPECT_NEAR(pod.mean()(set.spec.index(3, 0)), WaveSet::U0, 1e-13);  // the mean flow left out of the modes
  // a degenerate pair is any rotation within its span: the true modes lie in it
  const auto cos_k = [&](int p) { return [p](double x) { return std::cos(WaveSet::k(p) * x); }; };
  const auto sin_k = [&](int p) { return [p](double x) { return std::sin(WaveSet::k(p) * x); }; };
  EXPECT_NEAR(in_span(pod, set.mode(0, cos_k(2)), 0, 2), 1.0, 1e-12);
  EXPECT_NEAR(in_span(pod, set.mode(0, sin_k(2)), 0, 2), 1.0, 1e-12);
  EXPECT_NEAR(in_span(pod, set.mode(1, cos_k(4)), 2, 2), 1.0, 1e-12);
  EXPECT_NEAR(in_span(pod, set.mode(1, sin_k(4)), 2, 2), 1.0, 1e-12);
  EXPECT_NEAR(in_span(pod, set.mode(1, cos_k(2)), 4, 1), 1.0, 1e-12);
  // and the coefficients of mode 5 are the standing wave's, A3 |cos k3 x|_w cos ω3 t (up to sign)
  const Eigen::MatrixXd a = pod_coefficients(pod, frames);
  ASSERT_EQ(a.rows(), WaveSet::m);
  const double sign = a(0, 4) > 0 ? 1 : -1;
  for (int s = 0; s < WaveSet::m; ++s)
    EXPECT_NEAR(a(s, 4), sign * WaveSet::A3 * std::sqrt(1.92) * std::cos(WaveSet::w(5) * s * WaveSet::Ts), 1e-12) << s;
}

// The frames as a run writes them: chosen by time and every k-th, with their times, steps and
// the union of their masks; the values are the frames' float32 roundings.
TEST(PodTraining, LoadsARunsFramesFromItsPvd) {
  const WaveSet set;
  const fs::path dir = scratch("waves");
  std::vector<hifi::SampledFrame> frames;
  for (int s = 0; s < WaveSet::m; ++s) frames.push_back(set.frame(s));
  write_run(dir, frames);
  const SampledFrames all = set.in_memory();
  const SampledFrames f = load_sampled_frames(dir, {"u_mps", "v_mps"}, 0.03, 2, 0.115);
  EXPECT_EQ(f.run, "panto_pod_training_waves");
  ASSERT_EQ(f.frames(), 5);  // 0.03, 0.05, 0.07, 0.09, 0.11 s
  EXPECT_EQ(f.raster, all.raster);
  for (int j = 0; j < 5; ++j) {
    const int s = 3 + 2 * j;
    EXPECT_NEAR(f.time_s(j), s * WaveSet::Ts, 1e-15);
    EXPECT_EQ(f.steps[std::size_t(j)], 10 * (s + 1));
    for (Eigen::Index p = 0; p < f.snapshots.rows(); ++p)
      ASSERT_EQ(f.snapshots(p, j), double(float(all.snapshots(p, s)))) << p;
  }
  EXPECT_EQ(f.masked, all.masked);  // five frames cover the three positions of the body
  const SampledFrames p = load_sampled_frames(dir, {"p_m2ps2"});
  EXPECT_EQ(p.frames(), WaveSet::m);
  EXPECT_EQ(p.snapshots.rows(), WaveSet::nx * WaveSet::ny);

  auto message = [&](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([&] { load_sampled_frames(dir, {"u_mps", "w_mps"}); })
                .find("pod.fields[1] = \"w_mps\": no such point array (the frame holds u_mps, v_mps, p_m2ps2)"),
            std::string::npos)
      << message([&] { load_sampled_frames(dir, {"u_mps", "w_mps"}); });
  EXPECT_NE(message([&] { load_sampled_frames(dir, {"u_mps"}, 0.15); }).find("frames = 1: expected at least 2 frames"),
            std::string::npos);
  EXPECT_NE(message([&] { load_sampled_frames(scratch("none"), {"u_mps"}); }).find("sampled/sampled.pvd"), std::string::npos);
}

// The error definition on a hand example: points weighted 1 and 3, and an excluded one (weight
// 0) whose values must not count. Σ_t ‖x − x̂‖² = (0 + 3·1) + (1·1 + 0) = 4, Σ_t ‖x − x̄‖² =
// (1 + 3·1) + (0 + 3·4) = 16: E = √(4/16) = 1/2.
TEST(PodTraining, FieldErrorIsTheRelativeL2OverTime) {
  Eigen::MatrixXd x(3, 2), xhat(3, 2);
  x << 2, 1, 0, 3, 9, -4;
  xhat << 2, 0, 1, 3, 0, 0;
  const FieldErrorSums s = field_error_sums(x, xhat, Eigen::Vector3d(1, 1, 5), Eigen::Vector3d(1, 3, 0));
  EXPECT_EQ(s.error, 4.0);
  EXPECT_EQ(s.reference, 16.0);
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.relative(), 0.5);
  FieldErrorSums total = s;
  total += field_error_sums(x.col(0), x.col(0), Eigen::Vector3d(1, 1, 5), Eigen::Vector3d(1, 3, 0));  // + 0 / 4
  EXPECT_EQ(total.relative(), std::sqrt(4.0 / 20.0));
  EXPECT_TRUE(std::isnan(FieldErrorSums{}.relative()));
}

// The coefficient models recover a known linear system driven by two inputs
// (tests/fit/test_systems.h: ARX(2) with a delayed and a direct input), here as the dynamics of
// a coefficient in physical units a = 0.3 + 2 y with inputs u = offset + scale · u_model.
// Exact data, and a grid in which one candidate (na 2, nb 2) holds the system: least squares
// gives it to round-off (the second input's extra tap 0) and the free run reproduces the
// held-back run; the output-error refinement starts there and stays.
TEST(PodTraining, CoefficientModelsRecoverAKnownLinearDynamics) {
  const std::vector<rom::InputChannel> inputs = {{"heave", "m", 0.01, 0.002}, {"velocity", "m/s", -0.1, 0.05}};
  auto physical = [&](const TrainingRun& r) {
    TrainingRun p = r;
    for (int j = 0; j < 2; ++j) p.u.col(j) = (inputs[std::size_t(j)].offset + inputs[std::size_t(j)].scale * r.u.col(j).array()).matrix();
    p.y = (0.3 + 2.0 * r.y.array()).matrix();
    return p;
  };
  const TrainingSet model_units = testing::make_set(1500, 3, testing::Disturbance::kEquationWhite, 0.0, 2);
  TrainingSet set(4e-4, {{"heave", "m"}, {"velocity", "m/s"}}, {{"a1", "m/s*m"}});
  for (const auto& r : model_units.runs()) set.add_run(physical(r));
  const TrainingRun held_back = physical(testing::make_run("held_back", 800, 99, testing::Disturbance::kEquationWhite, 0.0));
  TrainingSet validation(4e-4, set.inputs(), set.outputs());
  validation.add_run(held_back);
  for (bool oe : {false, true}) {
    PodArxSettings s;
    s.na = {1, 2};
    s.nb = {1, 2};
    s.delays = {1, 0};
    s.output_error = oe;
    const std::vector<rom::OutputModel> m = fit_coefficient_models(set, inputs, s, &validation);
    ASSERT_EQ(m.size(), 1u);
    const rom::OutputModel& c = m[0];
    EXPECT_EQ(c.model.orders(), (rom::ArxOrders{2, {2, 2}, {1, 0}})) << oe;
    EXPECT_TRUE(c.with_constant);
    EXPECT_NEAR(c.model.a()(0), 1.5, 1e-9) << oe;
    EXPECT_NEAR(c.model.a()(1), -0.7, 1e-9) << oe;
    // b in the coefficient's own scaling: true b × 2 / scale
    const double to_true = c.scale / 2.0;
    EXPECT_NEAR(c.model.b()[0](0) * to_true, 1.0, 1e-9) << oe;
    EXPECT_NEAR(c.model.b()[0](1) * to_true, 0.5, 1e-9) << oe;
    EXPECT_NEAR(c.model.b()[1](0) * to_true, -0.8, 1e-9) << oe;
    EXPECT_NEAR(c.model.b()[1](1) * to_true, 0.0, 1e-9) << oe;
    // a = 0.3 at model input 0: c = (0.3 − mean)/scale · A(1)
    EXPECT_NEAR(c.mean + c.scale * c.model.steady_state_output(Eigen::Vector2d::Zero()), 0.3, 1e-9) << oe;
    EXPECT_GT(c.validation.fit_percent, 100 - 1e-6) << oe;
    EXPECT_EQ(c.fit.termination == "linear least squares", !oe);
  }
}

// A synthetic run of two spatial patterns (one in u, one in v on a 20 × 10 raster) whose
// amplitudes are first-order systems of the two inputs, c1 = 0.9 c1 + 3 u1 + 1.5 u2 and
// c2 = 0.6 c2 − 2 u2, past a body held at one place in training and at another in the held-back
// run. Any mix of c1 and c2 is an ARX(2, 2) of the inputs, so however the POD rotates the two
// modes the grid holds the exact model: the held-back run's field is reproduced to the frames'
// float32 rounding (6e-8 relative per value; E is 5e-7 for the projection and the free run alike,
// 7e-7 from the model file's float32 modes: bounds 2e-6 and 3e-6). The body of
// the held-back run covers points the POD keeps: they are left out of its fit and its error.
TEST(PodTraining, PodArxOfASyntheticRunReproducesAHeldBackRun) {
  const hifi::RasterSpec spec{-1.0, 1.0, 0.0, 1.0, 20, 10};
  auto pattern_u = [&](int i, int j) { return std::sin(kPi * (i + 0.5) / 20) * std::cos(kPi * (j + 0.5) / 10); };
  auto pattern_v = [&](int i, int j) { return std::cos(2 * kPi * (i + 0.5) / 20) * std::sin(kPi * (j + 0.5) / 10); };
  auto make = [&](const fs::path& dir, int frames, std::uint64_t seed, int body_i) {
    std::mt19937_64 engine(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    InputSeries in;
    // inputs at twice the frame rate, in physical units of the test model (heave m, velocity m/s)
    in.time_s = 0.2 + 2e-4 * Eigen::VectorXd::LinSpaced(2 * frames, 0, 2 * frames - 1).array();
    in.u.resize(2 * frames, 2);
    for (int k = 0; k < 2 * frames; ++k) in.u.row(k) << 0.01 * normal(engine), 0.1 * normal(engine);
    double c1 = 0, c2 = 0;
    std::vector<hifi::SampledFrame> out;
    for (int s = 0; s < frames; ++s) {
      const double u1 = in.u(2 * s, 0) / 0.01, u2 = in.u(2 * s, 1) / 0.1;
      c1 = 0.9 * c1 + 3 * u1 + 1.5 * u2;
      c2 = 0.6 * c2 - 2 * u2;
      hifi::SampledFrame f;
      f.time_s = in.time_s(2 * s);
      f.step = 50 * (s + 1);
      f.spec = spec;
      f.fields = {{"u_mps", std::vector<double>(200)}, {"v_mps", std::vector<double>(200)}};
      f.mask.assign(200, hifi::SampleMask::flow);
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 20; ++i) {
          const std::size_t p = std::size_t(spec.index(i, j));
          if (std::abs(i - body_i) <= 1 && j >= 4 && j <= 6) {
            f.mask[p] = hifi::SampleMask::body;
            continue;
          }
          f.fields[0].values[p] = 10 + 0.1 * c1 * pattern_u(i, j);
          f.fields[1].values[p] = 0.1 * c2 * pattern_v(i, j) + 0.05 * c1 * pattern_v(i, j);
        }
      out.push_back(f);
    }
    write_run(dir, out);
    return PodRun{dir, in};
  };
  PodTrainSettings s;
  s.runs = {make(scratch("train"), 300, 11, 5)};
  s.validation_runs = {make(scratch("held_back"), 200, 12, 14)};
  s.modes = 2;
  s.arx.na = {1, 2};
  s.arx.nb = {1, 2};
  s.arx.output_error = false;
  rom::SurrogateModel model = rom::testing::two_body_model();
  std::vector<std::string> lines;
  const PodTrainReport r = train_pod_arx(s, model, [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(model.pod.size(), 1u);
  const rom::PodField& f = model.pod[0];
  EXPECT_EQ(f.components, (std::vector<std::string>{"u_mps", "v_mps"}));
  EXPECT_EQ(f.raster.nx, 20);
  EXPECT_NEAR(f.raster.origin_m.x(), -0.95, 1e-15);
  EXPECT_NEAR(f.arx.sample_time_s, 4e-4, 1e-15);
  EXPECT_EQ(r.frames, 300);
  EXPECT_EQ(r.excluded_points, 9);
  EXPECT_EQ(r.modes_99_percent, 2);  // float32 rounding is all the rest holds
  ASSERT_EQ(f.arx.coefficients.size(), 2u);
  for (const auto& c : f.arx.coefficients) {
    EXPECT_EQ(c.model.orders().na, 2);
    EXPECT_GT(c.validation.fit_percent, 99.99);
  }
  EXPECT_EQ(r.validation.frames, 198);  // the first two frames start the models (their lags)
  EXPECT_LT(r.validation.projection, 2e-6);
  EXPECT_LT(r.validation.pod_arx, 2e-6);
  EXPECT_EQ(f.arx.field_error, r.validation.pod_arx);
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_EQ(r.summary["modes_kept"], 2);

  // the model file keeps it, and the field rebuilt from the read model is what the fit checked
  const fs::path dir = scratch("model");
  rom::write_surrogate(dir, model);
  const rom::SurrogateModel back = rom::read_surrogate(dir);
  const SampledFrames held = load_sampled_frames(s.validation_runs[0].dir, s.fields);
  const FieldError e = field_error(back, back.pod[0], {held}, {s.validation_runs[0].inputs});
  EXPECT_LT(e.pod_arx, 3e-6);  // float32 modes in the file
  // a rebuilt frame reads back as a sampled frame on the same raster
  const Eigen::MatrixXd a = rom::simulate_pod_coefficients(
      back, back.pod[0], interpolate_inputs(s.validation_runs[0].inputs, held.time_s, "inputs"), pod_coefficients(back.pod[0].pod, held));
  rom::write_pod_frame(dir / "frame.vti", back.pod[0], rom::reconstruct_fields(back.pod[0], a.row(50)).col(0), held.time_s(50), 50);
  const hifi::SampledFrame g = hifi::read_sampled_frame(dir / "frame.vti");
  EXPECT_EQ(g.spec.nx, 20);
  EXPECT_NEAR(g.spec.x0_m, -1.0, 1e-12);
  EXPECT_NEAR(g.spec.y1_m, 1.0, 1e-12);
  EXPECT_NEAR(g.time_s, held.time_s(50), 1e-15);
  const hifi::SampledField* u = g.field("u_mps");
  ASSERT_NE(u, nullptr);
  const int p = spec.index(3, 2);
  EXPECT_NEAR(u->values[std::size_t(p)], held.snapshots(p, 50), 1e-4);
  EXPECT_EQ(g.mask[std::size_t(spec.index(5, 5))], hifi::SampleMask::body);  // the training body's place

  // bad input names the field
  rom::SurrogateModel empty;
  EXPECT_THROW(train_pod_arx(s, empty), InputError);
  PodTrainSettings wide = s;
  wide.runs[0].inputs.u.conservativeResize(Eigen::NoChange, 3);
  EXPECT_THROW(train_pod_arx(wide, model), InputError);
}

// A small moving overset run (two cylinders, the upper one heaving) writes its raster frames; the
// loader reads them with their times and the union of the bodies' masks, and the POD of them
// leaves out every point a body covered.
TEST(PodTraining, ReadsTheFramesOfASmallOversetRun) {
  Config config = Config::from_file(fs::path(PANTO_SOURCE_DIR) / "tests/data/two_cylinders_overset.toml");
  for (const char* o : {"solver.end_time_s=0.4", "solver.spin_up_s=0.2", "motion.type=\"harmonic\"", "motion.body=\"upper\"",
                        "motion.amplitude_m=[0.0, 0.3]", "motion.frequency_Hz=1.0", "output.sampled_every=1",
                        "output.sampled_window_m=[-2.0, 4.0, -3.0, 3.0]", "output.sampled_points=[30, 30]"})
    config.apply_override(o);
  ConfigSection root = config.root();
  const hifi::HifiCase c = hifi::HifiCase::from_config(root, config);
  const fs::path dir = scratch("overset_run");
  fs::create_directories(dir / "timeseries");
  Log log;
  log.set_quiet(true);
  ASSERT_TRUE(hifi::run_flow(c, dir, {.quiet = true, .log = &log}).ok());

  const SampledFrames f = load_sampled_frames(dir, {"u_mps", "v_mps"}, 0.1, 2);
  ASSERT_EQ(f.frames(), 4);  // 0.1, 0.2, 0.3, 0.4 s
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(f.time_s(j), 0.1 * (j + 1), 1e-12);
    EXPECT_EQ(f.steps[std::size_t(j)], 2 * (j + 1));
  }
  EXPECT_EQ(f.raster.nx, 30);
  EXPECT_NEAR(f.raster.spacing_m.x(), 0.2, 1e-15);
  EXPECT_NEAR(f.raster.origin_m.y(), -2.9, 1e-12);
  const hifi::RasterSpec spec{-2.0, 4.0, -3.0, 3.0, 30, 30};
  auto at = [&](double x, double y) { return spec.index(int((x - spec.x0_m) / spec.dx_m()), int((y - spec.y0_m) / spec.dy_m())); };
  // the upper cylinder's centre moves as 1.2 + 0.3 sin(2π t): 1.38 m at 0.1 and 0.4 s, 1.49 m at
  // 0.2 and 0.3 s; the lower one stays at −1.2 m; the wake is flow in every frame
  EXPECT_TRUE(f.masked[std::size_t(at(0.0, -1.2))]);
  EXPECT_TRUE(f.masked[std::size_t(at(0.0, 1.2 + 0.3 * std::sin(2 * kPi * 0.2)))]);
  EXPECT_TRUE(f.masked[std::size_t(at(0.0, 1.2 + 0.3 * std::sin(2 * kPi * 0.1)) + spec.size())]);  // v rows too
  EXPECT_FALSE(f.masked[std::size_t(at(3.0, 0.0))]);
  EXPECT_GT(f.snapshots(at(3.0, 0.0), 3), 0.1);  // the wake flows downstream
  const rom::Pod pod = sampled_pod({f});
  EXPECT_EQ(pod.modes_kept(), 3);  // 4 frames less the mean
  for (Eigen::Index p = 0; p < pod.points(); ++p) EXPECT_EQ(pod.weights()(p) == 0, bool(f.masked[std::size_t(p)]));
  // and the motion series the run wrote interpolates onto the frames
  const CsvTable m = read_csv(dir / "timeseries" / "motion.csv");
  InputSeries in;
  in.time_s = Eigen::Map<const Eigen::VectorXd>(m.column("time_s").data(), Eigen::Index(m.rows()));
  in.u = Eigen::Map<const Eigen::VectorXd>(m.column("y_m").data(), Eigen::Index(m.rows()));
  const Eigen::MatrixXd u = interpolate_inputs(in, f.time_s, "motion");
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(u(j, 0), 0.3 * std::sin(2 * kPi * f.time_s(j)), 1e-12);
}

}  // namespace
}  // namespace panto::fit
