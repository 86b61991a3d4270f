#include "implab/plant_factory.h"

#include "implab/analytic_plant.h"

namespace implab {

std::unique_ptr<Plant> createPlant(const Scenario& sc) {
  switch (sc.sim.plant) {
    case PlantKind::kAnalytic: return std::make_unique<AnalyticPlant>(sc.arm);
    case PlantKind::kBox2D:
      throw ScenarioError("sim.plant", "sim.plant = \"box2d\" is not available in this build");
  }
  return nullptr;
}

}  // namespace implab
