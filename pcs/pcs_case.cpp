#include "pcs/pcs_case.h"

#include <algorithm>
#include <cctype>
#include <map>

#include <cmath>

#include "core/error.h"
#include "core/units.h"
#include "pcs/plausibility.h"

namespace panto::pcs {

double PcsCase::speed_mps() const { return kmh_to_mps(speed_kmh); }
double PcsCase::duration_s() const { return (run_in_m + evaluation_m) / speed_mps(); }

namespace {

std::map<AeroModel, ExternalAeroReader>& external_aero_readers() {
  static std::map<AeroModel, ExternalAeroReader> readers;
  return readers;
}

}  // namespace

void register_external_aero(AeroModel model, ExternalAeroReader reader) {
  PANTO_CHECK(model != AeroModel::kNone && model != AeroModel::kConstant && model != AeroModel::kTable,
              "only models implemented above pcs are registered");
  external_aero_readers()[model] = std::move(reader);
}

std::unique_ptr<AeroLoad> AeroConfig::make(const PcsCase& c) const {
  if (external) return external->make(c);
  const int dof = c.pantograph.dof();
  if (model == AeroModel::kNone) return std::make_unique<NoAero>();
  if (model == AeroModel::kConstant) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dof);
    for (int i = 0; i < dof; ++i) f(i) = forces_N[std::size_t(i)];
    return std::make_unique<ConstantAero>(f);
  }
  std::vector<std::string> cols = columns;
  cols.resize(std::size_t(dof));
  return std::make_unique<TableAero>(read_csv(file), time_column, cols, scale, time_offset_s,
                                     repeat, file);
}

std::unique_ptr<AeroLoad> PcsCase::make_frame_aero(AeroLoad& inner) const {
  if (frame_aero.model != FrameAeroModel::kQuasiSteady) return nullptr;
  const FourBarKinematics kin(kinematics);
  const FourBarPose& w = kin.working_pose();
  const Eigen::Vector2d upper = w.F_m - w.D_m;
  return std::make_unique<FrameAero>(inner, frame_aero, speed_mps(), frame_mass("lower_arm"), frame_mass("upper_frame"),
                                     w.delta_rad, std::atan2(upper.y(), upper.x()), kinematics.AD_m,
                                     kinematics.DF_m);
}

int PcsCase::frame_mass(const std::string& name) const {
  for (int i = 0; i < pantograph.dof(); ++i)
    if (pantograph.names[std::size_t(i)] == name) return i;
  throw InputError("frame_aero.model", "\"quasi_steady\"",
                   "a pantograph with a mass named \"" + name + "\" (the Table 1 preset has lower_arm and upper_frame)");
}

namespace {

void read_frame_aero(ConfigSection s, PcsCase& c) {
  auto& f = c.frame_aero;
  f.model = s.choice<FrameAeroModel>("model");
  if (f.model == FrameAeroModel::kNone) return;
  f.lower_arm_diameter_m = s.number("lower_arm_diameter_m");
  f.upper_frame_diameter_m = s.number("upper_frame_diameter_m");
  f.normal_drag_coefficient = s.number("normal_drag_coefficient");
  f.density_kg_per_m3 = s.number("density_kg_per_m3");
  c.frame_mass("lower_arm");  // fail now, naming the key
  c.frame_mass("upper_frame");
}

void read_pantograph(ConfigSection s, PcsCase& c) {
  const std::string preset = s.string("preset");
  if (preset == "custom") {
    c.pantograph = LumpedPantograph{};
  } else {
    c.pantograph = LumpedPantograph::preset(preset);
  }
  auto& p = c.pantograph;
  if (auto m = s.optional_numbers("masses_kg")) p.mass_kg = *m;
  if (auto k = s.optional_numbers("stiffness_N_per_m")) p.stiffness_N_per_m = *k;
  if (auto d = s.optional_numbers("damping_Ns_per_m")) p.damping_Ns_per_m = *d;
  if (p.mass_kg.empty()) s.fail("masses_kg", "required with preset = \"custom\" (bottom to top)");
  const std::size_t n = p.mass_kg.size();
  if (p.stiffness_N_per_m.size() != n)
    s.fail("stiffness_N_per_m", "expected " + std::to_string(n) + " values, one per mass");
  if (p.damping_Ns_per_m.size() != n)
    s.fail("damping_Ns_per_m", "expected " + std::to_string(n) + " values, one per mass");
  if (s.has("mass_names")) {
    p.names = s.strings("mass_names");
    if (p.names.size() != n) s.fail("mass_names", "expected " + std::to_string(n) + " names, one per mass");
    for (std::size_t i = 0; i < n; ++i) {
      const std::string& name = p.names[i];
      const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
      });
      if (!word) s.fail("mass_names[" + std::to_string(i) + "]", "expected a name of letters, digits and _");
      for (std::size_t j = 0; j < i; ++j)
        if (p.names[j] == name) s.fail("mass_names[" + std::to_string(i) + "]", "\"" + name + "\" names two masses");
    }
  } else if (p.names.size() != n) {
    p.names.clear();
    for (std::size_t i = 0; i < n; ++i)
      p.names.push_back(i + 1 == n ? "pan_head" : "mass_" + std::to_string(i + 1));
  }
  for (std::size_t i = 1; i < n; ++i)
    if (p.stiffness_N_per_m[i] <= 0)
      s.fail("stiffness_N_per_m[" + std::to_string(i) + "]",
             "must be > 0 (only the spring to the ground may be 0)");
  // Named overrides of the pan-head, the design variables of the optimisation.
  int head = p.top();
  for (int i = 0; i < p.dof(); ++i)
    if (p.names[std::size_t(i)] == "pan_head") head = i;
  if (auto m = s.optional_number("pan_head_mass_kg")) p.mass_kg[std::size_t(head)] = *m;
  if (auto k = s.optional_number("pan_head_stiffness_N_per_m"))
    p.stiffness_N_per_m[std::size_t(head)] = *k;

  c.uplift_mode = s.choice<UpliftMode>("uplift");
  if (c.uplift_mode == UpliftMode::kGiven)
    c.uplift_N = s.number("uplift_N");
  else if (s.has("uplift_N"))
    s.fail("uplift_N", "only with uplift = \"given\"; with uplift = \"target\" the uplift is computed");
}

void read_catenary(ConfigSection s, PcsCase& c) {
  auto& k = c.stiffness;
  // The Table 2 reading (docs/catenary.md) unless the case gives k0 itself.
  const K0From k0_from = s.choice<K0From>("k0_from", s.has("k0_N_per_m") ? K0From::kValue : K0From::kMidspanString);
  if (k0_from == K0From::kValue) {
    if (!s.has("k0_N_per_m"))
      s.fail("k0_from", "needs catenary.k0_N_per_m (or leave k0_from out: k0 from the mid-span string stiffness)");
    k.k0_N_per_m = s.number("k0_N_per_m");
  }
  const auto coeff = s.numbers("k_coefficients");
  for (int i = 0; i < 5; ++i) k.k[std::size_t(i)] = coeff[std::size_t(i)];
  auto& w = c.wire;
  w.span_m = s.number("span_m");
  k.L_m = s.number("stiffness_span_m", w.span_m);
  if (auto pos = s.optional_numbers("dropper_positions_m")) {
    w.dropper_positions_m = *pos;
    for (std::size_t i = 0; i < pos->size(); ++i)
      if ((*pos)[i] >= w.span_m || (i > 0 && (*pos)[i] <= (*pos)[i - 1]))
        s.fail("dropper_positions_m[" + std::to_string(i) + "]",
               "droppers must increase strictly and lie inside the span (0, span_m)");
    const double spacing = w.span_m / double(pos->size() + 1);
    k.L1_m = s.number("stiffness_dropper_spacing_m", spacing);
  } else {
    const double spacing = s.number("dropper_spacing_m");
    if (spacing > w.span_m) s.fail("dropper_spacing_m", "must not exceed span_m");
    // a real span has a handful of droppers; this bound keeps a typo from building millions
    if (w.span_m / spacing > 1000) s.fail("dropper_spacing_m", "at least span_m / 1000 (at most 1000 droppers a span)");
    w.dropper_positions_m = ContactWireShape::uniform_droppers(w.span_m, spacing);
    k.L1_m = s.number("stiffness_dropper_spacing_m", spacing);
  }
  w.linear_density_kg_per_m = s.number("wire_density_kg_per_m");
  w.tension_N = s.number("wire_tension_N");
  // k0 as given (Eq. 8), or scaled so that k at mid-span equals the static stiffness of the
  // contact and messenger wires as taut strings loaded at mid-span, 4 (T_cw + T_mw) / L_s.
  if (k0_from == K0From::kMidspanString) {
    if (s.has("k0_N_per_m"))
      s.fail("k0_N_per_m", "not with k0_from = \"midspan_string\" (k0 is derived); remove one");
    const double t_mw = s.number("messenger_tension_N");
    k.k0_N_per_m = 1.0;
    const double shape_mid = k.at(0.5 * w.span_m);
    if (shape_mid <= 0) s.fail("k_coefficients", "k at mid-span must be > 0 for k0_from = \"midspan_string\"");
    k.k0_N_per_m = 4 * (w.tension_N + t_mw) / w.span_m / shape_mid;
  }
  c.start_position_m = s.number("start_position_m");
  const double k_min = k.min_over_period();
  if (k_min <= 0)
    s.fail("k_coefficients", "k(t) of Eq. 8 drops to " + format_value(k_min) +
                                 " N/m over a period: the stiffness must stay > 0");
}

void read_run(ConfigSection s, PcsCase& c) {
  c.speed_kmh = s.number("speed_kmh");
  c.time_step_s = s.number("time_step_s");
  c.substeps = int(s.integer("substeps"));
  c.newmark.beta = s.number("newmark_beta");
  c.newmark.gamma = s.number("newmark_gamma");
  c.period_m = common_period_m({c.stiffness.L_m, c.stiffness.L1_m, c.wire.span_m});
  c.mean_stiffness_N_per_m = c.stiffness.mean_over_period();
  c.mean_wire_height_m = c.wire.mean_height_m();
  const double unit_m = s.choice<WindowUnit>("window_unit") == WindowUnit::kPeriod ? c.period_m : c.wire.span_m;
  c.run_in_m = s.number("run_in") * unit_m;
  c.evaluation_m = s.number("evaluation") * unit_m;
}

void read_band(ConfigSection s, const std::string& key, double out[2]) {
  const auto b = s.numbers(key);
  if (!(b[1] > b[0])) s.fail(key, "expected [f_min_Hz, f_max_Hz] with f_max > f_min");
  out[0] = b[0];
  out[1] = b[1];
}

void read_statistics(ConfigSection s, PcsCase& c) {
  c.lowpass_Hz = s.number("lowpass_Hz");
  if (c.lowpass_Hz >= 0.5 / c.time_step_s)
    s.fail("lowpass_Hz", "must be below the Nyquist frequency 1/(2 time_step_s)");
  read_band(s, "contact_force_band_Hz", c.force_band_Hz);
  read_band(s, "contact_point_band_Hz", c.contact_point_band_Hz);
  read_band(s, "lower_arm_band_Hz", c.lower_arm_band_Hz);
  const double target = en50367_target_mean_force_N(c.speed_kmh);
  c.target_mean_force_N = s.number("target_mean_force_N", target);
}

void read_aero(ConfigSection s, const Config& config, PcsCase& c) {
  auto& a = c.aero;
  a.model = s.choice<AeroModel>("model");
  const int n = c.pantograph.dof();
  if (a.model == AeroModel::kConstant) {
    a.forces_N = s.numbers("forces_N");
    if (int(a.forces_N.size()) != n)
      s.fail("forces_N", "expected " + std::to_string(n) + " values, one per mass (bottom to top)");
  } else if (a.model == AeroModel::kSurrogate) {
    const auto it = external_aero_readers().find(a.model);
    if (it == external_aero_readers().end())
      s.fail("model", "a model this build can make (\"" + std::string(enum_names(a.model)[std::size_t(a.model)]) +
                          "\" is implemented above pcs and registered by the panto application; none is here)");
    a.external = it->second(s, config, c);
  } else if (a.model == AeroModel::kTable) {
    a.file = config.resolve_path(s.string("file")).string();
    a.time_column = s.string("time_column");
    a.scale = s.number("scale");
    a.time_offset_s = s.number("time_offset_s");
    a.repeat = s.boolean("repeat");
    // Column per mass: a table { pan_head = "lift_head_N", ... } keyed by mass name.
    ConfigSection cols = s.section("columns");
    a.columns.assign(std::size_t(n), "");
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const std::string& name = c.pantograph.names[std::size_t(i)];
      if (cols.has(name)) {
        a.columns[std::size_t(i)] = cols.string(name);
        any = true;
      }
    }
    if (!any) {
      std::string names;
      for (const auto& nm : c.pantograph.names) names += (names.empty() ? "" : ", ") + nm;
      s.fail("columns", "expected a table mapping masses (" + names + ") to CSV columns");
    }
    const CsvTable probe = read_csv(a.file);  // fail now, naming the file and column
    probe.column(a.time_column);
    for (const auto& col : a.columns)
      if (!col.empty()) probe.column(col);
  }
}

}  // namespace

PcsCase PcsCase::from_config(ConfigSection root, const Config& config) {
  PcsCase c;
  ConfigSection cs = root.section("case");
  c.name = cs.string("name", "pcs");
  read_pantograph(root.section("pantograph"), c);
  read_catenary(root.section("catenary"), c);
  read_run(root.section("run"), c);
  read_statistics(root.section("statistics"), c);
  c.output_stride = int(root.section("run").integer("output_stride", derived_output_stride(c)));
  read_aero(root.section("aero"), config, c);
  read_frame_aero(root.section("frame_aero"), c);
  return c;
}

}  // namespace panto::pcs
