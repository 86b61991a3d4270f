#include "implab/plant.h"

#include <string>

namespace implab {

const char* plantKindName(PlantKind k) { return k == PlantKind::kBox2D ? "box2d" : "analytic"; }

bool parsePlantKind(const std::string& name, PlantKind* out) {
  if (name == "analytic")
    *out = PlantKind::kAnalytic;
  else if (name == "box2d")
    *out = PlantKind::kBox2D;
  else
    return false;
  return true;
}

}  // namespace implab
