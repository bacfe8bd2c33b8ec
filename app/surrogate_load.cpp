#include "app/surrogate_load.h"

#include <memory>

#include "core/config.h"
#include "core/error.h"
#include "pcs/pcs_case.h"
#include "rom/surrogate_aero.h"
#include "rom/surrogate_model.h"

namespace panto::app {

namespace {

class SurrogateFactory final : public pcs::ExternalAeroFactory {
 public:
  SurrogateFactory(rom::SurrogateModel m, rom::SurrogateAeroSettings s) : model_(std::move(m)), settings_(std::move(s)) {}
  std::unique_ptr<pcs::AeroLoad> make(const pcs::PcsCase& c) const override {
    return std::make_unique<rom::SurrogateAero>(model_, settings_, c.pantograph.dof());
  }

 private:
  rom::SurrogateModel model_;
  rom::SurrogateAeroSettings settings_;
};

int mass_of(ConfigSection s, const std::string& key, const pcs::PcsCase& c) {
  const std::string name = s.string(key);
  for (int i = 0; i < c.pantograph.dof(); ++i)
    if (c.pantograph.names[std::size_t(i)] == name) return i;
  std::string names;
  for (const auto& n : c.pantograph.names) names += (names.empty() ? "\"" : ", \"") + n + "\"";
  s.fail(key, "one of the pantograph's masses: " + names);
}

std::shared_ptr<const pcs::ExternalAeroFactory> read_surrogate_load(ConfigSection aero, const Config& config,
                                                                    const pcs::PcsCase& c) {
  // a dimensionless model becomes the physical one of this run's speed
  rom::SurrogateModel model = rom::at_speed(rom::read_surrogate(config.resolve_path(aero.string("surrogate"))),
                                            c.speed_mps(), aero.number("density_kg_per_m3"), "aero.surrogate");
  rom::SurrogateAeroSettings s;
  s.seed = std::uint64_t(aero.integer("seed"));
  s.noise = aero.boolean("noise");
  const std::vector<ConfigSection> inputs = aero.sections("input"), outputs = aero.sections("output");
  if (inputs.size() != model.inputs.size())
    aero.fail("input", "one [[aero.input]] per model input (the model has " + std::to_string(model.inputs.size()) +
                           ", this case " + std::to_string(inputs.size()) + ")");
  if (outputs.size() != model.outputs.size())
    aero.fail("output", "one [[aero.output]] per model output (the model has " + std::to_string(model.outputs.size()) +
                            ", this case " + std::to_string(outputs.size()) + ")");
  for (ConfigSection in : inputs) {
    rom::SurrogateInputBinding b;
    b.quantity = in.string("quantity") == "velocity" ? rom::SurrogateInputBinding::Quantity::kVelocity
                                                     : rom::SurrogateInputBinding::Quantity::kDisplacement;
    b.mass = mass_of(in, "mass", c);
    if (in.has("relative_to")) b.relative_to = mass_of(in, "relative_to", c);
    if (in.has("origin"))
      b.origin = in.number("origin");
    else
      b.origin_at_start = true;
    s.inputs.push_back(b);
  }
  for (ConfigSection out : outputs) s.outputs.push_back({mass_of(out, "mass", c), out.number("span_m")});
  // the model's own checks (units of the bound quantities, spans), now rather than at the run
  rom::SurrogateAero probe(model, s, c.pantograph.dof());
  return std::make_shared<SurrogateFactory>(std::move(model), std::move(s));
}

}  // namespace

void register_surrogate_load() { pcs::register_external_aero(pcs::AeroModel::kSurrogate, read_surrogate_load); }

}  // namespace panto::app
