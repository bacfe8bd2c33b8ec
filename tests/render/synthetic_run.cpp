#include "synthetic_run.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/vtk.h"

namespace panto::render::test {

namespace fs = std::filesystem;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void write_pcs_run(const fs::path& dir, double mean_force_N) {
  fs::create_directories(dir / "timeseries");
  const std::vector<std::string> masses = {"lower_arm", "upper_frame", "pan_head", "contact_strip"};
  std::ofstream csv(dir / "timeseries" / "pcs.csv");
  csv << "# source: synthetic test run\n# sample_step_s: 0.001\n";
  csv << "time_s,contact_force_N,contact_force_filtered_N,stiffness_N_per_m,wire_height_m,contact_point_height_m,in_contact";
  for (const auto& m : masses) csv << ",x_" << m << "_m,v_" << m << "_mps,a_" << m << "_mps2,aero_" << m << "_N";
  csv << ",lower_arm_angle_deg,upper_frame_angle_deg\n";
  double sum = 0, sum2 = 0, mx = -1e9, mn = 1e9;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const double t = 0.001 * (k + 1);
    const double slow = 40 * std::sin(2 * kPi * 1.6 * t), fast = 15 * std::sin(2 * kPi * 7.0 * t);
    const double f = mean_force_N + slow + fast;
    sum += f;
    sum2 += f * f;
    mx = std::max(mx, f);
    mn = std::min(mn, f);
    const double wire = -0.02 * std::cos(2 * kPi * 1.6 * t);
    csv << t << "," << f << "," << mean_force_N + slow << "," << 3500 + 800 * std::cos(2 * kPi * 1.6 * t) << "," << wire
        << "," << wire + 0.004 * std::sin(2 * kPi * 1.6 * t) << ",1";
    for (std::size_t m = 0; m < masses.size(); ++m) {
      const double x = (0.01 + 0.005 * m) * std::sin(2 * kPi * 1.6 * t + 0.2 * m);
      csv << "," << x << "," << 0.1 * std::cos(2 * kPi * 1.6 * t) << "," << std::sin(2 * kPi * 7 * t) << ","
          << 5 + 2 * std::sin(2 * kPi * 3 * t + m);
    }
    csv << "," << 40 + 0.5 * std::sin(2 * kPi * 1.6 * t) << "," << 75 - 0.4 * std::sin(2 * kPi * 1.6 * t) << "\n";
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double target = 0.00097 * 300 * 300 + 70;  // EN 50367 at 300 km/h
  nlohmann::ordered_json s;
  s["kind"] = "pcs";
  s["case"] = "synthetic_300kmh";
  auto stats = [&](double m, double d) {
    return nlohmann::ordered_json{{"mean_N", m},           {"std_N", d},
                                  {"max_N", mx},           {"min_N", mn},
                                  {"stat_max_N", m + 3 * d}, {"stat_min_N", m - 3 * d},
                                  {"range_N", mx - mn},    {"loss_of_contact_percent", 0.0},
                                  {"longest_loss_ms", 0.0}};
  };
  s["contact_force"] = stats(mean, sd);
  s["contact_force_filtered"] = stats(mean, 0.9 * sd);
  s["uplift"] = {{"max_mm", 24.0}};
  s["contact_point"] = {{"amplitude_mm", 4.0}, {"peak_to_peak_mm", 8.0}};
  s["en50367"] = {{"target_mean_N", target}, {"mean_ok", std::abs(mean - target) < 0.1 * target},
                  {"std_ok", sd < 0.3 * mean}, {"max_ok", mx < 350},
                  {"amplitude_ok", true}, {"pass", std::abs(mean - target) < 0.1 * target && sd < 0.3 * mean && mx < 350}};
  s["frequencies"] = {{"contact_force_Hz", 1.6}, {"contact_point_Hz", 1.6}};
  s["accelerations"] = {{"pan_head", {{"max_mps2", 12.0}, {"min_mps2", -11.0}}}};
  s["parameters"] = nlohmann::ordered_json::object();
  s["timing"] = {{"wall_s", 0.5}, {"simulated_s", 10.0}, {"steps", 10000}};
  s["comparison"] = {{"paper_sim", {{"mean_deviation_percent", 2.1}, {"max_deviation_percent", 6.3}}}};
  std::ofstream(dir / "summary.json") << s.dump(2) << "\n";
  std::ofstream(dir / "case.resolved.toml") << "[case]\nname = \"synthetic_300kmh\"\nkind = \"pcs\"\n\n"
                                               "[train]\nspeed_kmh = 300.0\n\n[pantograph]\n"
                                               "masses_kg = [7.12, 6.0, 5.8, 9.2]  # <Table 1> & \"paper\"\n";
}

void write_hifi_run(const fs::path& dir) {
  fs::create_directories(dir / "fields");
  fs::create_directories(dir / "timeseries");
  constexpr int kAround = 96, kRadial = 48;
  constexpr double kR = 0.05, kOuter = 1.5, kU = 10.0;
  std::vector<Eigen::Vector2d> nodes;
  for (int j = 0; j <= kRadial; ++j) {
    const double r = kR * std::pow(kOuter / kR, double(j) / kRadial);
    for (int i = 0; i <= kAround; ++i) {
      const double th = 2 * kPi * (i % kAround) / kAround;
      nodes.emplace_back(r * std::cos(th), r * std::sin(th));
    }
  }
  std::vector<double> U, p, vort, q, type;
  for (int j = 0; j < kRadial; ++j)
    for (int i = 0; i < kAround; ++i) {
      const Eigen::Vector2d c = 0.25 * (nodes[i + (kAround + 1) * j] + nodes[i + 1 + (kAround + 1) * j] +
                                        nodes[i + (kAround + 1) * (j + 1)] + nodes[i + 1 + (kAround + 1) * (j + 1)]);
      const double x = c.x(), y = c.y(), r2 = x * x + y * y;
      const double u = kU * (1 - kR * kR * (x * x - y * y) / (r2 * r2)), v = -kU * kR * kR * 2 * x * y / (r2 * r2);
      U.push_back(u);
      U.push_back(v);
      p.push_back(0.5 * (kU * kU - u * u - v * v));
      vort.push_back(0.0);
      q.push_back(-std::pow(2 * kU * kR * kR / (r2 * std::sqrt(r2)) / std::sqrt(r2), 2));
      type.push_back(1.0);
    }
  panto::write_vts(dir / "fields" / "fields_000100.vts", kAround, kRadial, nodes,
                   {{"U", 2, U}, {"p", 1, p}, {"vorticity", 1, vort}, {"Q", 1, q}, {"cellType", 1, type}});
  panto::write_pvd(dir / "fields" / "fields.pvd", {{0.01, "fields_000100.vts", 0}});
  std::ofstream csv(dir / "timeseries" / "forces.csv");
  csv << "# body: cylinder\ntime_s,Fx_N_per_m,Fy_N_per_m,Cd,Cl,max_courant,continuity_error_m2ps,pressure_iterations\n";
  for (int k = 0; k < 2000; ++k) {
    const double t = 5e-4 * k;
    csv << t << "," << 7.0 + 0.2 * std::sin(4 * kPi * 20 * t) << "," << 3.0 * std::sin(2 * kPi * 20 * t) << ","
        << 1.2 + 0.03 * std::sin(4 * kPi * 20 * t) << "," << 0.5 * std::sin(2 * kPi * 20 * t) << ",0.4,1e-9,12\n";
  }
  nlohmann::ordered_json s;
  s["kind"] = "hifi";
  s["case"] = "synthetic_cylinder";
  s["forces"] = {{"body", {{"mean_N", 7.0}, {"cd_mean", 1.2}, {"cl_rms", 0.35}, {"strouhal", 0.2},
                           {"shedding_frequency_Hz", 20.0}}}};
  s["timing"] = {{"wall_s", 3.0}, {"simulated_s", 1.0}, {"steps", 2000}, {"cells", kAround * kRadial}};
  std::ofstream(dir / "summary.json") << s.dump(2) << "\n";
  std::ofstream(dir / "case.resolved.toml") << "[case]\nname = \"synthetic_cylinder\"\nkind = \"hifi\"\n";
}

void write_sweep_run(const fs::path& dir, int parameters, bool optimum) {
  fs::create_directories(dir / "points");
  std::vector<double> p1 = {4, 5, 6, 7, 8}, p2 = parameters == 2 ? std::vector<double>{5000, 7500, 10000, 12500} : std::vector<double>{0};
  std::ofstream csv(dir / "sweep.csv");
  csv << "# case: synthetic sweep\n";
  csv << "point,pan_head.mass_kg" << (parameters == 2 ? ",pan_head.stiffness_N_per_m" : "")
      << ",contact_force.mean_N,contact_force.std_N,contact_force.max_N,uplift.max_mm,en50367.pass\n";
  int point = 0;
  nlohmann::ordered_json s;
  s["kind"] = "sweep";
  s["case"] = parameters == 2 ? "synthetic_sweep_2d" : "synthetic_sweep_1d";
  s["parameters"] = {{"pan_head.mass_kg", p1}};
  if (parameters == 2) s["parameters"]["pan_head.stiffness_N_per_m"] = p2;
  s["points"] = nlohmann::ordered_json::array();
  int best = -1;
  double best_sd = 1e300;
  for (double b : p2)
    for (double a : p1) {
      const double sd = 30 + 2 * (a - 6) * (a - 6) + (parameters == 2 ? 1e-7 * (b - 7500) * (b - 7500) : 0.0);
      char name[16];
      std::snprintf(name, sizeof name, "%03d", point);
      csv << point << "," << a;
      if (parameters == 2) csv << "," << b;
      csv << "," << 160 + a << "," << sd << "," << 160 + 3 * sd << "," << 20 + a << "," << (160 + 3 * sd < 350 ? 1 : 0)
          << "\n";
      if (point == 0 || (a == 6 && (parameters == 1 || b == 7500))) write_pcs_run(dir / "points" / name, 160 + a);
      s["points"].push_back({{"dir", std::string("points/") + name}, {"ok", true}});
      if (160 + 3 * sd < 350 && sd < best_sd) best_sd = sd, best = point;
      ++point;
    }
  s["timing"] = {{"wall_s", 1.0}, {"simulated_s", 50.0}, {"steps", 50000}};
  // As the sweep writes it when [sweep] optimum asks for one (app/run_case.cpp).
  if (optimum) s["optimum"] = {{"of", "contact_force.std_N"}, {"among", "points that pass EN 50367"}, {"point", best}};
  std::ofstream(dir / "summary.json") << s.dump(2) << "\n";
  std::ofstream(dir / "case.resolved.toml") << "[case]\nname = \"synthetic sweep\"\nkind = \"sweep\"\n";
}

}  // namespace panto::render::test
