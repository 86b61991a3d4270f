// The ramps of the live policy (live_policy.h): the state that carries each continuous parameter
// from its old value to the one set by an event. Part of the Simulator's state (SimState holds a
// copy), so a keyframe restored mid-ramp continues it bit for bit.
//
// Each ramped scalar (a per-axis key is two) is a segment: from a, to b, begun at step k0 (the
// Simulator's step count). Its value at step k, with t = (k − k0)·h, is computed in closed form,
// never accumulated, so it is exact up to one rounding at every step and independent of how the
// run was paced, paused or restored:
//   slew    a + sign(b − a)·min(rate·t, |b − a|)        (b from t = |b − a| / rate on)
//   filter  b + (a − b)·e^(−t/τ)                        (b from t = 40 τ on)
// This is the solution of the discrete low-pass p_{j+1} = p_j + (b − p_j)(1 − e^(−h/τ)) (and of
// p_{j+1} = p_j + clamp(b − p_j, ±rate·h) for slew), without its rounding drift.
// At the event (t = 0) the value is still a: the step after the event is the first that moves.
// A new target while a ramp runs starts a new segment from the value then in force; so does a
// change of live.* (instant then jumps to every target at once). A reset or a change of sim.step
// ends every ramp (the targets are in force at once).
#pragma once

#include <array>
#include <string>

#include "implab/scenario.h"

namespace implab {

class LiveRamps {
 public:
  static constexpr int kChannels = 13;  // kp, kv, mt x/y, dt x/y, kt x/y, wall x, y, angle, ke, be

  // True for the keys that take the policy (live_policy.h lists them).
  static bool takesPolicy(const std::string& key);

  // A live change at step k: `in_force` holds the values in force now (before the change), `next`
  // the new scenario (its live.* settings govern). Starts, continues or ends each segment.
  void retarget(const Scenario& in_force, const Scenario& next, long k);
  // Writes the ramped values at step k into *applied (whose other fields are the targets'); ends
  // the segments that have arrived. Returns true when a wall field was written.
  bool apply(long k, Scenario* applied);
  void clear() { active_ = 0; }
  bool active() const { return active_ != 0; }

  // The seconds after a change from `before` to `after` until it has arrived (slew: the largest
  // |Δ| / rate over the ramped keys that changed; filter: kFilterShownTaus·τ when any did; 0 for
  // instant or when none did).
  static double duration(const Scenario& before, const Scenario& after);
  // The same for a change made while earlier ones may still travel: over the ramped keys that
  // `after` changes from the targets `before`, each from its value `in_force` (slew: the largest
  // |after − in_force| / rate).
  static double duration(const Scenario& in_force, const Scenario& before, const Scenario& after);
  // A change for people: "Dt 2 → 200 (filter τ = 0.2 s)": the keys that differ (short names for
  // the gains), and the policy when a ramped key changed under slew or filter.
  static std::string describe(const Scenario& before, const Scenario& after);

 private:
  struct Segment {
    double from = 0.0, to = 0.0;
    long k0 = 0;
  };
  std::array<Segment, kChannels> seg_{};
  unsigned active_ = 0;  // bit i: channel i ramps
  LiveParams live_;      // the settings the segments run under
  double h_ = 0.0;       // sim.step they were begun at [s]
};

}  // namespace implab
