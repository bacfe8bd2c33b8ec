#include "rom/pod_arx.h"

#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/vtk.h"

namespace panto::rom {
namespace fs = std::filesystem;

Eigen::MatrixXd simulate_pod_coefficients(const SurrogateModel& model, const PodField& field, const Eigen::MatrixXd& inputs,
                                          const Eigen::MatrixXd& measured, std::optional<std::uint64_t> noise_seed) {
  const std::vector<OutputModel>& c = field.arx.coefficients;
  if (c.empty()) throw InputError("pod \"" + field.field + "\".arx", "none", "expected a POD field with POD-ARX models");
  if (inputs.cols() != Eigen::Index(model.inputs.size()))
    throw InputError("pod \"" + field.field + "\" inputs", std::to_string(inputs.cols()) + " columns",
                     "expected one per model input (" + std::to_string(model.inputs.size()) + ")");
  const Eigen::Index n = inputs.rows(), r = Eigen::Index(c.size());
  Eigen::MatrixXd u(n, inputs.cols());
  for (Eigen::Index j = 0; j < inputs.cols(); ++j)
    u.col(j) = (inputs.col(j).array() - model.inputs[std::size_t(j)].offset) / model.inputs[std::size_t(j)].scale;
  Eigen::MatrixXd a(n, r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const OutputModel& o = c[std::size_t(i)];
    Eigen::VectorXd y(n);
    Eigen::Index first = 0;  // the first simulated sample
    if (measured.size() != 0) {
      first = std::min<Eigen::Index>(o.model.orders().first_free_sample(), n);
      if (measured.cols() != r || measured.rows() < first)
        throw InputError("pod \"" + field.field + "\" measured coefficients",
                         std::to_string(measured.rows()) + " x " + std::to_string(measured.cols()),
                         "expected at least " + std::to_string(first) + " rows and one column per coefficient (" +
                             std::to_string(r) + ")");
      y = o.model.simulate(u, (measured.col(i).head(first).array() - o.mean) / o.scale);
    } else if (n > 0) {
      ArxModel::State s = o.model.rest_state(u.row(0).transpose());
      for (Eigen::Index k = 0; k < n; ++k) y(k) = o.model.step(s, u.row(k).transpose());
    }
    if (noise_seed && n > first) y.tail(n - first) += o.noise.simulate(n - first, *noise_seed + std::uint64_t(i));
    a.col(i) = (o.mean + o.scale * y.array()).matrix();
    if (first > 0) a.col(i).head(first) = measured.col(i).head(first);
  }
  return a;
}

Eigen::MatrixXd reconstruct_fields(const PodField& field, const Eigen::MatrixXd& coefficients) {
  const Pod& pod = field.pod;
  PANTO_CHECK(coefficients.cols() <= pod.modes_kept(), "no more coefficients than kept modes");
  Eigen::MatrixXd x = pod.modes().leftCols(coefficients.cols()) * coefficients.transpose();
  x.colwise() += pod.mean();
  return x;
}

void write_pod_frame(const fs::path& path, const PodField& field, const Eigen::VectorXd& values, double time_s, long step) {
  const PodRaster& r = field.raster;
  if (r.nx < 1 || r.ny < 1) throw InputError("pod \"" + field.field + "\".raster", "none", "expected a POD field on a raster");
  const std::vector<std::string> names = field.components.empty() ? std::vector<std::string>{field.field} : field.components;
  const long n = r.size();
  if (values.size() != n * long(names.size()))
    throw InputError("pod \"" + field.field + "\" frame", std::to_string(values.size()) + " values",
                     "expected " + std::to_string(n * long(names.size())) + " (the raster's points times the components)");
  const Eigen::VectorXd& w = field.pod.weights();
  std::vector<VtiField> arrays;
  std::vector<double> mask(std::size_t(n), 0.0);
  for (std::size_t c = 0; c < names.size(); ++c) {
    VtiField f{names[c], std::vector<double>(std::size_t(n)), VtiType::float32};
    for (long p = 0; p < n; ++p) {
      const Eigen::Index row = Eigen::Index(long(c) * n + p);
      f.values[std::size_t(p)] = values(row);
      if (w(row) == 0) mask[std::size_t(p)] = 1;
    }
    arrays.push_back(std::move(f));
  }
  for (auto& f : arrays)  // masked points hold 0, as in a sampled frame
    for (long p = 0; p < n; ++p)
      if (mask[std::size_t(p)] != 0) f.values[std::size_t(p)] = 0;
  arrays.push_back({"mask", std::move(mask), VtiType::uint8});
  const double x0 = r.origin_m.x() - 0.5 * r.spacing_m.x(), y0 = r.origin_m.y() - 0.5 * r.spacing_m.y();
  write_vti(path, r.origin_m, r.spacing_m, r.nx, r.ny, arrays,
            {{"TimeValue", {time_s}},
             {"step", {double(step)}},
             {"window_m", {x0, x0 + r.nx * r.spacing_m.x(), y0, y0 + r.ny * r.spacing_m.y()}}});
}

long write_pod_frames(const fs::path& dir, const PodField& field, const Eigen::MatrixXd& fields, double first_time_s,
                      double sample_time_s) {
  const double Ts = sample_time_s > 0 ? sample_time_s : field.arx.sample_time_s;
  if (!(Ts > 0)) throw InputError("pod \"" + field.field + "\" sample_time_s", std::to_string(Ts), "must be > 0");
  fs::create_directories(dir);
  std::vector<std::tuple<double, std::string, int>> entries;
  for (Eigen::Index k = 0; k < fields.cols(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "pod_%08ld.vti", long(k));
    const double t = first_time_s + double(k) * Ts;
    write_pod_frame(dir / name, field, fields.col(k), t, long(k));
    entries.emplace_back(t, name, 0);
  }
  write_pvd(dir / "pod.pvd", entries);
  return long(fields.cols());
}

}  // namespace panto::rom
