// The typed configuration of a pantograph–catenary run, read once from the case file.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "pcs/aero_load.h"
#include "pcs/case_keys.h"
#include "pcs/catenary.h"
#include "pcs/kinematics.h"
#include "pcs/newmark.h"
#include "pcs/pantograph.h"

namespace panto::pcs {

/// How the static uplift F_t on the lowest mass is found.
enum class UpliftMode { kTarget, kGiven };
constexpr std::array<std::string_view, 2> enum_names(UpliftMode) { return {"target", "given"}; }

/// Where k0 of Eq. 8 comes from: catenary.k0_N_per_m, or the wires as taut strings at mid-span.
enum class K0From { kValue, kMidspanString };
constexpr std::array<std::string_view, 2> enum_names(K0From) { return {"value", "midspan_string"}; }

/// The unit of run.run_in and run.evaluation.
enum class WindowUnit { kPeriod, kSpan };
constexpr std::array<std::string_view, 2> enum_names(WindowUnit) { return {"period", "span"}; }

/// The [aero] model. "surrogate" is implemented above pcs (the rom layer's surrogate): its
/// reader and factory are registered from the app layer (register_external_aero), so pcs knows
/// its name, never its code.
enum class AeroModel { kNone, kConstant, kTable, kSurrogate };
constexpr std::array<std::string_view, 4> enum_names(AeroModel) { return {"none", "constant", "table", "surrogate"}; }

struct PcsCase;

/// A load model built above pcs from its own [aero] keys: what its reader read, able to make
/// the load for the case (a fresh model, its state at rest, per run).
class ExternalAeroFactory {
 public:
  virtual ~ExternalAeroFactory() = default;
  virtual std::unique_ptr<AeroLoad> make(const PcsCase& c) const = 0;
};

/// Reads the model's keys of [aero] (each declared in the key table by the layer that
/// registers it), checks them against the case and returns its factory; throws InputError
/// naming the field for bad input.
using ExternalAeroReader =
    std::function<std::shared_ptr<const ExternalAeroFactory>(ConfigSection aero, const Config& config, const PcsCase& c)>;

/// Registers the reader of an [aero] model implemented above pcs (once per model, before cases
/// are read: the app layer does it at start). A case naming a model that has none gets an
/// InputError on aero.model.
void register_external_aero(AeroModel model, ExternalAeroReader reader);

struct AeroConfig {
  AeroModel model = AeroModel::kNone;
  std::vector<double> forces_N;  ///< constant: one per mass
  std::string file;              ///< table: CSV path (resolved)
  std::string time_column = "time_s";
  std::vector<std::string> columns;  ///< table: one per mass, "" = none
  double scale = 1.0;
  double time_offset_s = 0.0;
  bool repeat = true;
  std::shared_ptr<const ExternalAeroFactory> external;  ///< a model registered from above (surrogate)
  /// Builds the load for the case's pantograph.
  std::unique_ptr<AeroLoad> make(const PcsCase& c) const;
};

struct PcsCase {
  std::string name = "pcs";
  LumpedPantograph pantograph = LumpedPantograph::li2025_table1();
  UpliftMode uplift_mode = UpliftMode::kTarget;
  double uplift_N = 0;           ///< given, or the target formula's value after setup
  double target_mean_force_N = 0;  ///< 0.00097 v² + 70 unless set
  StiffnessFunction stiffness;
  ContactWireShape wire;
  double start_position_m = 0;
  double speed_kmh = 300;
  double time_step_s = 1e-4;
  int substeps = 1;
  NewmarkSettings newmark;
  double period_m = 0;        ///< repeat length of k(x) and y_c(x)
  double mean_stiffness_N_per_m = 0;  ///< k(x) averaged over its period
  double mean_wire_height_m = 0;      ///< y_c(x) averaged over a span
  double run_in_m = 0;        ///< discarded before the evaluation window
  double evaluation_m = 0;    ///< length of the evaluation window
  int output_stride = 10;     ///< every n-th step goes to timeseries/pcs.csv (derived by the reader)
  double lowpass_Hz = 20;
  double force_band_Hz[2] = {0.5, 50};
  double contact_point_band_Hz[2] = {0.5, 20};
  double lower_arm_band_Hz[2] = {0.1, 5};
  AeroConfig aero;
  FrameAeroSettings frame_aero;  ///< [frame_aero]: quasi-steady lower-arm and upper-frame lift
  FourBarGeometry kinematics = FourBarGeometry::reference();

  double speed_mps() const;
  double duration_s() const;
  /// With frame_aero.model = "quasi_steady": `inner` plus the frame members' quasi-steady
  /// lift at this case's speed and working pose; otherwise null (use `inner` as it is).
  std::unique_ptr<AeroLoad> make_frame_aero(AeroLoad& inner) const;
  /// The index of the mass called `name`; InputError naming frame_aero.model if none.
  int frame_mass(const std::string& name) const;
  /// Reads [pantograph], [catenary], [run], [statistics], [aero], [frame_aero] of a case.
  static PcsCase from_config(ConfigSection root, const Config& config);
};

}  // namespace panto::pcs
