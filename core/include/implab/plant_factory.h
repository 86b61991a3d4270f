// Creates the plant that a scenario's sim.plant names.
#pragma once

#include <memory>

#include "implab/plant.h"
#include "implab/scenario.h"

namespace implab {

std::unique_ptr<Plant> createPlant(const Scenario& sc);

}  // namespace implab
