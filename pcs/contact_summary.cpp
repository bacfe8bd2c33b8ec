#include "pcs/contact_summary.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/signal.h"
#include "core/units.h"

namespace panto::pcs {

ContactSettings ContactSettings::of(const PcsCase& c, double uplift_N) {
  ContactSettings s;
  s.speed_kmh = c.speed_kmh;
  s.target_mean_N = c.target_mean_force_N;
  s.lowpass_Hz = c.lowpass_Hz;
  for (int k = 0; k < 2; ++k) {
    s.force_band_Hz[k] = c.force_band_Hz[k];
    s.contact_point_band_Hz[k] = c.contact_point_band_Hz[k];
    s.lower_arm_band_Hz[k] = c.lower_arm_band_Hz[k];
  }
  s.uplift_N = uplift_N;
  return s;
}

std::vector<double> lowpass_contact_force(const std::vector<double>& f, double dt_s, double lowpass_Hz) {
  const double fs = 1.0 / dt_s;
  if (lowpass_Hz >= 0.5 * fs) return f;
  return lowpass_zero_phase(f, fs, lowpass_Hz);
}

ContactForceStatistics contact_force_statistics(std::span<const double> force_N, std::span<const double> filtered_N,
                                                double height_min_m, double height_max_m, double dt_s,
                                                const ContactSettings& s) {
  ContactForceStatistics out;
  out.lowpass_Hz = s.lowpass_Hz;
  out.uplift_N = s.uplift_N;
  out.raw = force_statistics(force_N, dt_s);
  out.filtered = force_statistics(filtered_N, dt_s);
  out.uplift_max_mm = 1000 * height_max_m;
  out.peak_to_peak_mm = 1000 * (height_max_m - height_min_m);
  out.amplitude_mm = 0.5 * out.peak_to_peak_mm;
  const double target = s.target_mean_N > 0 ? s.target_mean_N : en50367_target_mean_force_N(s.speed_kmh);
  out.en = en50367_check_target(out.filtered, target, out.amplitude_mm);
  out.en_raw = en50367_check_target(out.raw, target, out.amplitude_mm);
  return out;
}

ContactStatistics contact_statistics(const ContactRecord& r, const ContactSettings& s) {
  PANTO_CHECK(r.time_s.size() >= 16 && r.contact_force_filtered_N.size() == r.time_s.size(),
              "contact statistics need 16 samples and the filtered force of each");
  ContactStatistics out;
  const double dt = r.dt_s, fs = 1.0 / dt;
  const auto [lo, hi] = std::minmax_element(r.contact_point_height_m.begin(), r.contact_point_height_m.end());
  static_cast<ContactForceStatistics&>(out) =
      contact_force_statistics(r.contact_force_N, r.contact_force_filtered_N, *lo, *hi, dt, s);

  auto decimated = [&](const std::vector<double>& x, double f_top, double& fs_out) {
    const int stride = std::max(1, int(std::floor(fs / (10 * f_top))));
    fs_out = fs / stride;
    std::vector<double> y = stride > 1 ? lowpass_zero_phase(x, fs, std::min(f_top * 2, 0.4 * fs)) : x;
    std::vector<double> d;
    for (std::size_t i = 0; i < y.size(); i += std::size_t(stride)) d.push_back(y[i]);
    return d;
  };
  double fs_d = fs;
  const auto fc_d = decimated(r.contact_force_N, s.force_band_Hz[1], fs_d);
  out.f_contact_force_Hz = dominant_frequency_Hz(fc_d, fs_d, s.force_band_Hz[0], s.force_band_Hz[1]);
  const auto y_d = decimated(r.contact_point_height_m, s.contact_point_band_Hz[1], fs_d);
  out.f_contact_point_Hz = dominant_frequency_Hz(y_d, fs_d, s.contact_point_band_Hz[0], s.contact_point_band_Hz[1]);
  if (!r.lower_arm_angle_deg.empty())
    out.f_lower_arm_Hz = dominant_frequency_Hz(r.lower_arm_angle_deg, fs / r.kinematics_stride, s.lower_arm_band_Hz[0],
                                               s.lower_arm_band_Hz[1]);
  out.mass_names = r.mass_names;
  for (std::size_t i = 0; i < r.mass_names.size(); ++i) {
    MassStatistics m;
    m.x_mean_m = mean(r.x_m[i]);
    m.x_std_m = std_dev(r.x_m[i], m.x_mean_m);
    const auto [alo, ahi] = std::minmax_element(r.a_mps2[i].begin(), r.a_mps2[i].end());
    m.a_max_mps2 = *ahi;
    m.a_min_mps2 = *alo;
    m.aero_mean_N = mean(r.aero_N[i]);
    m.aero_std_N = std_dev(r.aero_N[i], m.aero_mean_N);
    out.masses.push_back(m);
  }
  if (!r.aero_N.empty()) {
    std::vector<double> total(r.aero_N[0].size(), 0.0);
    for (const auto& series : r.aero_N)
      for (std::size_t k = 0; k < total.size() && k < series.size(); ++k) total[k] += series[k];
    out.aero_total_mean_N = mean(total);
    out.aero_total_std_N = std_dev(total, out.aero_total_mean_N);
  }
  return out;
}

void ContactStatistics::write_json(Json& j) const {
  j["contact_force"] = raw.to_json();
  j["contact_force_filtered"] = filtered.to_json();
  j["contact_force_filtered"]["lowpass_Hz"] = lowpass_Hz;
  j["uplift"] = {{"max_mm", uplift_max_mm}, {"static_uplift_N", uplift_N}};
  j["contact_point"] = {{"amplitude_mm", amplitude_mm}, {"peak_to_peak_mm", peak_to_peak_mm}};
  j["en50367"] = en.to_json();
  j["en50367"]["judged_on"] = "contact_force_filtered";
  Json r = en_raw.to_json();
  for (const char* k : {"target_mean_N", "mean_tolerance_N", "max_limit_N", "amplitude_limit_mm"}) r.erase(k);
  j["en50367"]["raw"] = r;
  j["frequencies"] = {{"contact_force_Hz", f_contact_force_Hz},
                      {"contact_point_Hz", f_contact_point_Hz},
                      {"lower_arm_angle_Hz", f_lower_arm_Hz}};
  Json masses_j = Json::object(), acc = Json::object();
  for (std::size_t i = 0; i < mass_names.size(); ++i) {
    const MassStatistics& m = masses[i];
    masses_j[mass_names[i]] = {{"displacement_mean_mm", 1000 * m.x_mean_m}, {"displacement_std_mm", 1000 * m.x_std_m},
                               {"acceleration_max_mps2", m.a_max_mps2}, {"acceleration_min_mps2", m.a_min_mps2},
                               {"aero_mean_N", m.aero_mean_N}, {"aero_std_N", m.aero_std_N}};
    acc[mass_names[i]] = {{"max_mps2", m.a_max_mps2}, {"min_mps2", m.a_min_mps2}};
  }
  j["masses"] = masses_j;
  j["accelerations"] = acc;
  j["aero"] = {{"total_mean_N", aero_total_mean_N}, {"total_std_N", aero_total_std_N}};
}

const std::vector<std::string>& contact_summary_keys() {
  static const std::vector<std::string> keys = {"contact_force", "contact_force_filtered", "uplift", "contact_point",
                                                "en50367", "frequencies", "masses", "accelerations", "aero"};
  return keys;
}

}  // namespace panto::pcs
