// The run metrics accumulated in the lanes of a LaneArrays (lane_metrics.cpp): the batch engine's
// form of MetricsAccumulator::add(), for every lane at once. Internal to core.
#pragma once

#include <cstddef>

#include "batch/lane_arrays.h"
#include "implab/metrics.h"

namespace implab::batch {

// Zeroes the lane's figures and takes the run's constants (wall, normal, series stiffness) from
// its accumulator.
void loadLaneMetrics(LaneArrays& a, std::size_t lane, const MetricsAccumulator& acc);
// Feeds the sample now in the lanes (the one stepLanes() just evaluated) to every lane that is
// active and not fresh, runtime-dispatched to the best SIMD target.
void feedLaneMetrics(LaneArrays& a);
// The lane's figures, for MetricsAccumulator::finish().
MetricsState laneMetricsState(const LaneArrays& a, std::size_t lane);

}  // namespace implab::batch
