#include "implab/plant_factory.h"

#include "implab/analytic_plant.h"
#include "implab/box2d_plant.h"

namespace implab {

std::unique_ptr<Plant> createPlant(const Scenario& sc) {
  switch (sc.sim.plant) {
    case PlantKind::kAnalytic: return std::make_unique<AnalyticPlant>(sc.arm);
    case PlantKind::kBox2D: return std::make_unique<Box2DPlant>(sc.arm, sc.wall.rigid);
  }
  return nullptr;
}

}  // namespace implab
