#include "fit/free_run.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "core/config.h"
#include "core/csv.h"
#include "core/error.h"
#include "core/signal.h"
#include "fit/validation.h"

namespace panto::fit {
namespace fs = std::filesystem;

namespace {

constexpr int kMinSegment = 16, kMaxSegment = 4096;

std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : s) out.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '_');
  return out;
}

// A unit as the end of a column name: "N/m" → "N_per_m", "m/s" → "m_per_s".
std::string unit_suffix(const std::string& unit) {
  std::string out;
  for (char c : unit) {
    if (c == '/')
      out += "_per_";
    else if (std::isalnum(static_cast<unsigned char>(c)))
      out.push_back(c);
    else if (!out.empty() && out.back() != '_')
      out.push_back('_');
  }
  return out.empty() ? "1" : out;
}

std::string meta(const CsvTable& t, const std::string& key, const fs::path& file) {
  for (const auto& [k, v] : t.metadata)
    if (k == key) return v;
  throw InputError(file.string() + ": metadata '" + key + "' missing (expected a file panto rom train writes)");
}

double meta_number(const CsvTable& t, const std::string& key, const fs::path& file) {
  const std::string v = meta(t, key, file);
  try {
    return std::stod(v);
  } catch (const std::exception&) {
    throw InputError(file.string() + ": " + key, "'" + v + "'", "a number");
  }
}

}  // namespace

std::vector<FreeRun> free_runs(const rom::SurrogateModel& m, const TrainingSet& set, bool validation) {
  if (set.inputs().size() != m.inputs.size() || set.outputs().size() != m.outputs.size())
    throw InputError("free run channels", std::to_string(set.inputs().size()) + " inputs, " +
                                              std::to_string(set.outputs().size()) + " outputs",
                     "the model's " + std::to_string(m.inputs.size()) + " and " + std::to_string(m.outputs.size()));
  const Eigen::Index ni = Eigen::Index(m.inputs.size());
  Eigen::RowVectorXd offset(ni), scale(ni);
  for (Eigen::Index j = 0; j < ni; ++j) {
    offset(j) = m.inputs[std::size_t(j)].offset;
    scale(j) = m.inputs[std::size_t(j)].scale;
  }
  std::vector<FreeRun> out;
  for (std::size_t o = 0; o < m.outputs.size(); ++o) {
    const rom::OutputModel& om = m.outputs[o];
    const int n0 = om.model.orders().first_free_sample();
    for (const TrainingRun& run : set.runs()) {
      if (run.samples() <= n0) continue;
      const Eigen::MatrixXd u = ((run.u.rowwise() - offset).array().rowwise() / scale.array()).matrix();
      const Eigen::VectorXd y = run.y.col(Eigen::Index(o));
      const Eigen::VectorXd sim = om.model.simulate(u, (y.array() - om.mean) / om.scale);
      const Eigen::Index n = run.samples() - n0;
      FreeRun f;
      f.output = om.name;
      f.unit = om.unit;
      f.run = run.name;
      f.validation = validation;
      f.sample_time_s = m.sample_time_s;
      f.start_time_s = run.start_time_s + double(n0) * m.sample_time_s;
      f.measured = y.tail(n);
      f.simulated = (om.mean + om.scale * sim.tail(n).array()).matrix();
      f.fit_percent = fit_percent(f.measured, f.simulated);
      out.push_back(std::move(f));
    }
  }
  return out;
}

ResidualPsd residual_psd(const std::vector<const FreeRun*>& runs) {
  ResidualPsd r;
  Eigen::Index shortest = -1;
  for (const FreeRun* f : runs)
    if (f->measured.size() >= kMinSegment && (shortest < 0 || f->measured.size() < shortest)) shortest = f->measured.size();
  if (shortest < 0) return r;
  int L = kMinSegment;
  while (2 * L <= kMaxSegment && 2 * L <= shortest / 4) L *= 2;
  r.segment_length = L;
  for (const FreeRun* f : runs) {
    if (f->measured.size() < L) continue;
    const Eigen::VectorXd e = f->residual();
    const Spectrum s = welch_psd(std::vector<double>(e.data(), e.data() + e.size()), 1.0 / f->sample_time_s, L);
    const int segments = int((e.size() - L) / (L / 2) + 1);  // welch_psd's count, 50 % overlap
    if (r.frequency_Hz.empty()) {
      r.frequency_Hz = s.frequency_Hz;
      r.psd.assign(s.amplitude.size(), 0.0);
    }
    for (std::size_t k = 0; k < r.psd.size(); ++k) r.psd[k] += segments * s.amplitude[k];
    r.segments += segments;
  }
  for (double& v : r.psd) v /= r.segments;
  return r;
}

std::vector<fs::path> write_fit_records(const fs::path& model_dir, const std::vector<FreeRun>& runs) {
  const fs::path dir = model_dir / "fit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<fs::path> written;
  const long per_file = std::max(1000L, std::min(kMaxFitRowsPerFile, kMaxFitRows / long(std::max<std::size_t>(1, runs.size()))));
  std::set<std::string> names;
  std::vector<std::string> outputs;
  for (const FreeRun& f : runs) {
    if (std::find(outputs.begin(), outputs.end(), f.output) == outputs.end()) outputs.push_back(f.output);
    std::string stem = safe_name(f.output) + "_" + safe_name(f.run);
    for (int k = 2; names.count(stem); ++k) stem = safe_name(f.output) + "_" + safe_name(f.run) + "_" + std::to_string(k);
    names.insert(stem);
    const Eigen::Index n = f.measured.size();
    const long every = std::max(1L, long((n + per_file - 1) / per_file));
    CsvTable t;
    t.metadata = {{"kind", "free_run"},
                  {"output", f.output},
                  {"unit", f.unit},
                  {"run", f.run},
                  {"role", f.validation ? "validation" : "training"},
                  {"sample_time_s", format_value(f.sample_time_s)},
                  {"samples", std::to_string(n)},
                  {"every", std::to_string(every)},
                  {"fit_percent", format_value(f.fit_percent)}};
    std::vector<double> time, y, sim, res;
    for (Eigen::Index k = 0; k < n; k += every) {
      time.push_back(f.start_time_s + double(k) * f.sample_time_s);
      y.push_back(f.measured(k));
      sim.push_back(f.simulated(k));
      res.push_back(f.measured(k) - f.simulated(k));
    }
    const std::string u = unit_suffix(f.unit);
    t.add_column("time_s", time);
    t.add_column("measured_" + u, y);
    t.add_column("simulated_" + u, sim);
    t.add_column("residual_" + u, res);
    written.push_back(dir / (stem + ".csv"));
    write_csv(written.back(), t);
  }
  for (const std::string& output : outputs) {
    std::vector<const FreeRun*> of;
    std::string run_names;
    for (const FreeRun& f : runs)
      if (f.output == output) {
        of.push_back(&f);
        run_names += (run_names.empty() ? "" : ", ") + f.run;
      }
    const ResidualPsd p = residual_psd(of);
    if (p.frequency_Hz.empty()) continue;
    CsvTable t;
    t.metadata = {{"kind", "residual_psd"},
                  {"output", output},
                  {"unit", "(" + of.front()->unit + ")^2/Hz"},
                  {"role", of.front()->validation ? "validation" : "training"},
                  {"runs", run_names},
                  {"segment_length", std::to_string(p.segment_length)},
                  {"segments", std::to_string(p.segments)}};
    t.add_column("frequency_Hz", p.frequency_Hz);
    t.add_column("residual_psd_" + unit_suffix(of.front()->unit) + "_squared_per_Hz", p.psd);
    written.push_back(dir / (safe_name(output) + "_residual_psd.csv"));
    write_csv(written.back(), t);
  }
  return written;
}

FitRecords read_fit_records(const fs::path& model_dir) {
  FitRecords r;
  const fs::path dir = model_dir / "fit";
  if (!fs::is_directory(dir)) return r;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const CsvTable t = read_csv(file);
    const std::string kind = meta(t, "kind", file);
    if (kind == "free_run") {
      if (t.names.size() != 4) throw InputError(file.string() + ": expected 4 columns (time, measured, simulated, residual)");
      FreeRun f;
      f.output = meta(t, "output", file);
      f.unit = meta(t, "unit", file);
      f.run = meta(t, "run", file);
      f.validation = meta(t, "role", file) == "validation";
      f.sample_time_s = meta_number(t, "sample_time_s", file);
      f.every = int(meta_number(t, "every", file));
      f.fit_percent = meta_number(t, "fit_percent", file);
      f.start_time_s = t.rows() ? t.columns[0][0] : 0.0;
      f.measured = Eigen::Map<const Eigen::VectorXd>(t.columns[1].data(), Eigen::Index(t.rows()));
      f.simulated = Eigen::Map<const Eigen::VectorXd>(t.columns[2].data(), Eigen::Index(t.rows()));
      r.runs.push_back(std::move(f));
    } else if (kind == "residual_psd") {
      if (t.names.size() != 2) throw InputError(file.string() + ": expected 2 columns (frequency, PSD)");
      ResidualPsd p;
      p.frequency_Hz = t.columns[0];
      p.psd = t.columns[1];
      p.segment_length = int(meta_number(t, "segment_length", file));
      p.segments = int(meta_number(t, "segments", file));
      r.residual_psd[meta(t, "output", file)] = std::move(p);
    } else {
      throw InputError(file.string() + ": kind", "'" + kind + "'", "free_run or residual_psd");
    }
  }
  return r;
}

}  // namespace panto::fit
