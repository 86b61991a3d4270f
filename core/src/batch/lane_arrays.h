// The batch engine's structure-of-arrays: one array of doubles per quantity, one element per lane
// (a run), so that a SIMD vector holds the same quantity of several runs. Internal to core.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace implab::batch {

// Every per-lane quantity: parameters (set once per run), state, and the outputs of the last
// evaluation. Flags are stored as 0.0 / 1.0.
enum Field : int {
  // Arm, gains, filter, wall, step.
  kL1,
  kL2,
  kM1,
  kM2,
  kG,
  kKp,
  kKv,
  kMt1,
  kMt2,
  kDt1,
  kDt2,
  kKt1,
  kKt2,
  kImpOn,
  kWallOn,
  kWx,
  kWy,
  kN1,
  kN2,
  kKe,
  kBe,
  kH,
  kHalfH,   // 0.5 * h
  kSixthH,  // h / 6.0
  kTScale,  // 10^d for h's d decimals (t_k = round(k h 10^d) / 10^d), 0 when d < 0
  kRMax,
  kRMin,  // the reach annulus, l1 + l2 − ε and |l1 − l2| + ε
  // Trajectory: linear (ramp, hold, segment) p = a + v t on (0, dur), a before, b after; or circle.
  kCircle,
  kTa1,
  kTa2,
  kTb1,
  kTb2,
  kTv1,
  kTv2,
  kTDur,
  kCx,
  kCy,
  kRadius,
  kOmega,
  kPhase,
  // Lane control: active (advancing), fresh (just loaded: evaluate at k = 0, do not advance).
  kActive,
  kFresh,
  // State at t_k = k h.
  kK,
  kQ1,
  kQ2,
  kQd1,
  kQd2,
  kE1,
  kE2,
  kEd1,
  kEd2,
  // Evaluated at the state: sines and cosines of θ, ë_k, u_k and the sample's outputs.
  kS1,
  kC1,
  kS2,
  kC2,
  kEdd1,
  kEdd2,
  kU1,
  kU2,
  kX1,
  kX2,
  kPd1,
  kPd2,
  kPr1,
  kPr2,
  kF1,
  kF2,
  kPen,
  kContact,
  kStageContact,  // a later RK4 stage of the step that led here touched the wall
  kOutOfReach,
  kSuspect,  // the divergence check must look at this lane
  kTime,     // t_k on h's decimal grid, as Simulator::evaluate gives it
  kA1,       // θ̈ at the state with u_k held: the first RK4 stage of the next step, whose
  kA2,       // arguments evaluate has already computed (the same formula, so the same bits)
  // The run metrics (lane_metrics.cpp): constants of the run, then MetricsState's figures.
  kMWall,
  kMN1,
  kMN2,
  kMPw1,
  kMPw2,
  kMKSeries,
  kMHasContact,
  kMFirstContact,
  kMPeak,
  kMImpact,
  kMFinal,
  kMPredicted,
  kMOvershoot,
  kMLosses,
  kMMaxPen,
  kMReach,
  kMMaxTrack,
  kMInContact,
  kMSettleStarted,
  kMSettleStartT,
  kMLastOutside,
  kFieldCount
};

// kLanes lanes, fixed at compile time: a field's address is then the object's plus a constant, so
// the kernels address every field from one register (with a run-time count each load needed its
// own address arithmetic: the kernel took 5% longer).
class LaneArrays {
 public:
  static constexpr std::size_t kLanes = 32;  // 4 AVX-512 vectors, 8 AVX2 vectors
  static constexpr std::size_t lanes() { return kLanes; }
  double* operator[](Field f) { return data_[f]; }
  const double* operator[](Field f) const { return data_[f]; }
  double& at(Field f, std::size_t lane) { return data_[f][lane]; }
  double at(Field f, std::size_t lane) const { return data_[f][lane]; }

 private:
  alignas(64) double data_[kFieldCount][kLanes] = {};  // every field's start on 64 bytes
};

// Advances every active lane one step (fresh lanes are only evaluated), runtime-dispatched to the
// best SIMD target of the CPU. Lanes are independent: a lane's result never depends on the others.
// Returns whether any active lane is suspect (kSuspect: the divergence check must look at it).
bool stepLanes(LaneArrays& a);
// The SIMD target stepLanes dispatches to, e.g. "AVX3".
const char* laneTargetName();
// The compiled targets this CPU supports, best first; restrict the dispatch to one ("" undoes).
std::vector<std::string> laneTargets();
bool forceLaneTarget(const std::string& name);

}  // namespace implab::batch
