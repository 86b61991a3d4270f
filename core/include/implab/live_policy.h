// How a parameter changed during a run travels to its new value (scenario keys live.policy,
// live.rate, live.tau; core/MODEL.md, "Gentle live gain changes").
//
//   instant  the new value is in force from the next step on (the paper's behaviour; default)
//   slew     it moves toward the new value at live.rate units per second (in each key's own unit:
//            N·s/m per second for Dt, m per second for wall.x), a straight line that arrives
//            |Δ| / rate seconds after the change
//   filter   a first-order low-pass with time constant live.tau [s]: after a step from a to b at
//            t = 0 the value is b + (a − b) e^(−t/τ), sampled exactly at every step t = j·h
//
// Which keys take the policy: the continuous gains and wall parameters (control.kp, control.kv,
// impedance.mt, impedance.dt, impedance.kt, wall.x, wall.y, wall.normal_deg, wall.ke, wall.be),
// per axis for the per-axis ones. Everything else is instant: switches (impedance.enabled,
// wall.enabled, wall.rigid), choices (sim.plant, trajectory.type, live.policy), the arm, the
// trajectory (it defines Pd(t) as a whole) and the live.* keys themselves.
#pragma once

#include <string>

namespace implab {

enum class LivePolicy { kInstant, kSlew, kFilter };

const char* livePolicyName(LivePolicy p);  // "instant", "slew", "filter"
bool parseLivePolicy(const std::string& name, LivePolicy* out);

struct LiveParams {
  LivePolicy policy = LivePolicy::kInstant;
  double rate = 100.0;  // slew rate [units of the key / s], > 0
  double tau = 0.1;     // filter time constant [s], > 0

  bool operator==(const LiveParams&) const = default;
};

// A filter is taken to have arrived after this many τ (e^−5 < 1% of the step left): the length
// the timeline draws. The ramp itself goes on until kFilterEndTaus·τ, then holds the target
// exactly (e^−40 ≈ 4e−18 of the step is below a double's resolution of any value).
constexpr double kFilterShownTaus = 5.0;
constexpr double kFilterEndTaus = 40.0;

// "filter τ = 0.2 s", "slew 50 /s", "instant".
std::string describeLiveParams(const LiveParams& p);

}  // namespace implab
