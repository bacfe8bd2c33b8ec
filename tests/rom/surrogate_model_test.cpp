#include "rom/surrogate_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/json.h"
#include "tests/rom/test_models.h"

namespace panto::rom {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("panto_surrogate_model_" + name);
  fs::remove_all(dir);
  return dir;
}

SurrogateModel with_pod() {
  SurrogateModel m = testing::two_body_model(true);
  const int n = 50, snapshots = 8;
  Eigen::MatrixXd X(n, snapshots);
  for (int p = 0; p < n; ++p)
    for (int s = 0; s < snapshots; ++s) X(p, s) = std::sin(0.3 * p + s) + 0.1 * p * std::cos(0.7 * s);
  std::vector<bool> excluded(n, false);
  excluded[3] = excluded[4] = true;
  m.pod.push_back({"p", "Pa", Pod::compute(X, Eigen::VectorXd::LinSpaced(n, 1.0, 2.0), excluded, 3)});
  return m;
}

std::string message_of(const fs::path& dir) {
  try {
    read_surrogate(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

void edit_json(const fs::path& dir, const std::function<void(Json&)>& edit) {
  Json j = read_json(dir / "surrogate.json");
  edit(j);
  write_json_atomic(dir / "surrogate.json", j);
}

// Everything written is read back: doubles exactly (JSON holds 17 significant digits), the POD
// arrays to float precision (stored as float32).
TEST(SurrogateModel, RoundTrips) {
  const SurrogateModel m = with_pod();
  const fs::path dir = scratch("round_trip");
  write_surrogate(dir, m);
  EXPECT_TRUE(fs::exists(dir / "pod_p_modes.npy"));
  const SurrogateModel r = read_surrogate(dir);
  EXPECT_EQ(r.description, m.description);
  EXPECT_EQ(r.sample_time_s, m.sample_time_s);
  ASSERT_EQ(r.inputs.size(), 2u);
  EXPECT_EQ(r.inputs[1].name, "strip_velocity");
  EXPECT_EQ(r.inputs[1].unit, "m/s");
  EXPECT_EQ(r.inputs[0].scale, 0.01);
  ASSERT_EQ(r.outputs.size(), 2u);
  for (std::size_t o = 0; o < 2; ++o) {
    const auto &a = m.outputs[o], &b = r.outputs[o];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.mean, a.mean);
    EXPECT_EQ(b.scale, a.scale);
    EXPECT_EQ(b.model.orders(), a.model.orders());
    EXPECT_EQ(b.model.parameters(true), a.model.parameters(true));
    EXPECT_EQ(b.with_constant, a.with_constant);
    EXPECT_EQ(b.covariance, a.covariance);
    EXPECT_EQ(b.covariance_method, a.covariance_method);
    EXPECT_EQ(b.noise.coefficients(), a.noise.coefficients());
    EXPECT_EQ(b.noise.innovation_variance(), a.noise.innovation_variance());
    EXPECT_EQ(b.fit.termination, a.fit.termination);
    EXPECT_EQ(b.fit.iterations, a.fit.iterations);
    EXPECT_EQ(b.fit.loss_scale, a.fit.loss_scale);
    EXPECT_EQ(std::isnan(b.fit.initial_cost), std::isnan(a.fit.initial_cost));
    EXPECT_EQ(b.validation.runs, a.validation.runs);
    EXPECT_EQ(b.validation.frequency.size(), a.validation.frequency.size());
    ASSERT_EQ(b.validation.bands.size(), a.validation.bands.size());
  }
  EXPECT_EQ(r.outputs[0].validation.fit_percent, 87.5);
  EXPECT_EQ(r.outputs[0].validation.frequency[0].phase_error_rad, -0.05);
  EXPECT_TRUE(std::isnan(r.outputs[0].validation.bands[1].measured));  // null in the file
  EXPECT_FALSE(r.outputs[0].validation.bands[1].valid);
  EXPECT_TRUE(std::isnan(r.outputs[1].validation.fit_percent));
  ASSERT_EQ(r.training_runs.size(), 2u);
  EXPECT_EQ(r.training_runs[1].case_hash, "sha256:4567ef01");
  EXPECT_EQ(r.training_runs[1].samples, 3000);

  ASSERT_EQ(r.pod.size(), 1u);
  const Pod &p = m.pod[0].pod, &q = r.pod[0].pod;
  EXPECT_EQ(r.pod[0].unit, "Pa");
  EXPECT_EQ(q.energies(), p.energies());
  EXPECT_EQ(q.fluctuating_energy(), p.fluctuating_energy());
  ASSERT_EQ(q.modes_kept(), 3);
  for (Eigen::Index i = 0; i < p.modes().size(); ++i) ASSERT_EQ(q.modes()(i), double(float(p.modes()(i))));
  for (Eigen::Index i = 0; i < p.points(); ++i) {
    ASSERT_EQ(q.mean()(i), double(float(p.mean()(i))));
    ASSERT_EQ(q.weights()(i), double(float(p.weights()(i))));
  }
}

TEST(SurrogateModel, RoundTripsAPodFieldWithItsRasterAndPodArx) {
  const SurrogateModel m = testing::pod_arx_model();
  const fs::path dir = scratch("pod_arx");
  write_surrogate(dir, m);
  const SurrogateModel r = read_surrogate(dir);
  ASSERT_EQ(r.pod.size(), 1u);
  const PodField &a = m.pod[0], &b = r.pod[0];
  EXPECT_EQ(b.field, "velocity");
  EXPECT_EQ(b.components, a.components);
  EXPECT_EQ(b.raster, a.raster);
  EXPECT_EQ(b.arx.sample_time_s, a.arx.sample_time_s);
  EXPECT_EQ(b.arx.validation_runs, a.arx.validation_runs);
  EXPECT_EQ(b.arx.field_error, 0.375);
  EXPECT_EQ(b.arx.projection_error, 0.125);
  ASSERT_EQ(b.arx.coefficients.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const OutputModel &p = a.arx.coefficients[i], &q = b.arx.coefficients[i];
    EXPECT_EQ(q.name, p.name);
    EXPECT_EQ(q.unit, p.unit);
    EXPECT_EQ(q.mean, p.mean);
    EXPECT_EQ(q.scale, p.scale);
    EXPECT_EQ(q.model.orders(), p.model.orders());
    EXPECT_EQ(q.model.parameters(false), p.model.parameters(false));
    EXPECT_EQ(q.noise.coefficients(), p.noise.coefficients());
    EXPECT_EQ(q.validation.fit_percent, p.validation.fit_percent);
  }
  EXPECT_EQ(b.pod.modes_kept(), 2);
}

// A file written before POD-ARX (no components, raster or arx keys) reads as a POD without them.
TEST(SurrogateModel, PodWithoutRasterOrPodArxReadsAsBefore) {
  const fs::path dir = scratch("pod_old");
  write_surrogate(dir, testing::pod_arx_model());
  edit_json(dir, [](Json& j) {
    for (const char* k : {"components", "raster", "arx"}) j["pod"][0].erase(k);
  });
  const SurrogateModel r = read_surrogate(dir);
  ASSERT_EQ(r.pod.size(), 1u);
  EXPECT_TRUE(r.pod[0].components.empty());
  EXPECT_EQ(r.pod[0].raster.nx, 0);
  EXPECT_TRUE(r.pod[0].arx.empty());
  // and one without them is written without them
  const fs::path plain = scratch("pod_plain");
  write_surrogate(plain, with_pod());
  const Json j = read_json(plain / "surrogate.json");
  for (const char* k : {"components", "raster", "arx"}) EXPECT_FALSE(j["pod"][0].contains(k)) << k;
}

TEST(SurrogateModel, BadPodArxGivesOneClearLine) {
  const fs::path dir = scratch("pod_arx_bad");
  write_surrogate(dir, testing::pod_arx_model());
  const std::string good = read_json(dir / "surrogate.json").dump(2);
  auto restore = [&] { std::ofstream(dir / "surrogate.json") << good; };
  auto expect_line = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  };
  // cut inside the POD-ARX block
  std::ofstream(dir / "surrogate.json") << good.substr(0, good.find("\"coefficients\"", good.find("\"arx\"")) + 20);
  expect_line(message_of(dir), "invalid JSON");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["arx"]["coefficients"][1]["model"].erase("a"); });
  expect_line(message_of(dir), "pod[0].arx.coefficients[1].model.a: missing");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["arx"]["coefficients"].erase(1); });
  expect_line(message_of(dir), "pod[0].arx.coefficients = 1 models: expected one per kept mode (2)");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["raster"]["nx"] = 4; });
  expect_line(message_of(dir), "pod[0].points = 50: expected the raster's 20 points times 2 components");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["raster"]["spacing_m"] = {0.5}; });
  expect_line(message_of(dir), "pod[0].raster.spacing_m = [0.5]: expected 2 numbers");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["arx"]["coefficients"][0]["model"]["a"] = {1.5}; });
  expect_line(message_of(dir), "pod[0].arx.coefficients[0].model.a");

  restore();
  edit_json(dir, [](Json& j) { j["pod"][0]["arx"]["sample_time"] = 1; });
  expect_line(message_of(dir), "pod[0].arx.sample_time: unknown key");
}

TEST(SurrogateModel, TruncatedWrongOrNewerFilesGiveOneClearLine) {
  const fs::path dir = scratch("bad");
  write_surrogate(dir, with_pod());
  const std::string good = [&] {
    std::ifstream in(dir / "surrogate.json");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }();
  auto restore = [&] { std::ofstream(dir / "surrogate.json") << good; };
  auto expect_line = [](const std::string& msg, const std::string& part) {
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  };

  std::ofstream(dir / "surrogate.json") << good.substr(0, good.size() / 2);
  expect_line(message_of(dir), "invalid JSON");

  restore();
  edit_json(dir, [](Json& j) { j["schema_version"] = 2; });
  expect_line(message_of(dir), "schema_version = 2: this build reads surrogate files up to version 1");

  restore();
  edit_json(dir, [](Json& j) { j["format"] = "panto.summary"; });
  expect_line(message_of(dir), "format = \"panto.summary\": expected \"panto.surrogate\"");

  restore();
  edit_json(dir, [](Json& j) { j["outputs"][1]["model"].erase("a"); });
  expect_line(message_of(dir), "outputs[1].model.a: missing");

  restore();
  edit_json(dir, [](Json& j) { j["outputs"][0]["model"]["a"] = {1.6}; });
  expect_line(message_of(dir), "outputs[0].model.a = [1.6]: expected 2 numbers");

  restore();
  edit_json(dir, [](Json& j) { j["outputs"][0]["noise"]["orderr"] = 2; });
  expect_line(message_of(dir), "outputs[0].noise.orderr: unknown key");

  restore();
  edit_json(dir, [](Json& j) { j["outputs"][0]["model"]["a"] = {2.0, -0.5}; });  // a pole at 1.7
  expect_line(message_of(dir), "outputs[0].model.a");

  restore();
  fs::resize_file(dir / "pod_p_modes.npy", fs::file_size(dir / "pod_p_modes.npy") - 8);
  expect_line(message_of(dir), "truncated");

  write_surrogate(dir, with_pod());
  edit_json(dir, [](Json& j) { j["pod"][0]["points"] = 49; });
  expect_line(message_of(dir), "pod[0].mean_file = \"pod_p_mean.npy\": holds a (50, 1) array: expected (49, 1)");

  expect_line(message_of(scratch("missing")), "no such file");
}

}  // namespace
}  // namespace panto::rom
