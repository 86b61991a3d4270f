// Loads a scenario into one lane of a LaneArrays: its parameters and its initial state, exactly as
// the Simulator starts (θ = IK(Pd(0)), θ̇ = 0, e = ė = 0, k = 0). Internal to core.
#pragma once

#include <cstddef>

#include "batch/lane_arrays.h"
#include "implab/scenario.h"

namespace implab::batch {

// The lane becomes active and fresh: the next stepLanes() evaluates it at k = 0.
void loadLane(LaneArrays& a, std::size_t lane, const Scenario& sc);
// The lane stops taking part: inactive, with a finite state so that it costs nothing odd.
void clearLane(LaneArrays& a, std::size_t lane);
// Every lane inactive, holding a finite copy of sc (padding, before lanes take their runs).
void padLanes(LaneArrays& a, const Scenario& sc);

}  // namespace implab::batch
