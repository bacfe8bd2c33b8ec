// How the body grids of a flow run move, one kind per driver (DESIGN.md: hifi/coupling is
// where flow and structure meet; the drivers are its run-time side):
//   FixedDriver       no grid moves (single grids, and overset bodies held)
//   PrescribedDriver  each listed component on its own prescribed motion (harmonic, constant
//                     velocity, a table), the forces recorded, not fed back
//   SpringDriver      one body on springs, held until start_s, then coupled with sub-iterations
//   PantographDriver  the strip and pan-head grids held until start_s, then moved by the pcs
//                     pantograph–catenary model from the mean forces of the hold's second half
// A driver owns what its kind needs between steps (the hold, the sub-iterations' saved flow
// state, the structure and its relaxation), checkpoints it, and adds its own time series and
// summary keys.
#pragma once

#include <istream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/json.h"
#include "core/log.h"
#include "hifi/coupling/coupling.h"
#include "hifi/run/flow_system.h"
#include "hifi/run/hifi_case.h"
#include "hifi/run/recorder.h"

namespace panto::hifi {

/// What one step of a driver did.
struct DriverStep {
  StepReport flow;
  bool moved = false;        ///< the grids moved this step: a row of motion.csv
  Motions motion;            ///< of the moving components at tⁿ⁺¹, from their reference poses
  SectionForces forces;      ///< on them at tⁿ⁺¹, N/m
  int coupling_iterations = 1;
  double interface_residual_m = 0;
};

class MotionDriver {
 public:
  virtual ~MotionDriver() = default;
  /// "fixed", "harmonic", ..., "prescribed", "spring", "pantograph".
  virtual std::string kind() const = 0;
  /// The body grids it moves, in the order of its motions and forces (empty: none).
  const std::vector<std::string>& moving() const { return moving_; }
  /// Places the grids for the first step: at t = 0, or where a loaded checkpoint left them.
  virtual void start(FlowSystem& fs) = 0;
  /// Opens the driver's own time series (before the first step).
  virtual void open_series(Recorder&, Log&) {}
  /// One flow step tⁿ → tⁿ⁺¹ with the grids moving as the driver says.
  virtual DriverStep step(FlowSystem& fs, Recorder& rec, Log& log) = 0;
  /// The committed state between steps, for checkpoints; a driver built from the same case and
  /// loaded continues bit-identically. Throws std::runtime_error for a state of another case.
  virtual void save(std::ostream&) const {}
  virtual void load(std::istream&) {}
  /// The driver's summary keys ("response", "pantograph") from the run's time series.
  virtual void summarise(const FlowSystem&, const Recorder&, Json&) const {}

 protected:
  std::vector<std::string> moving_;
};

/// The driver of the case's [motion].
std::unique_ptr<MotionDriver> make_motion_driver(const HifiCase& c);

}  // namespace panto::hifi
