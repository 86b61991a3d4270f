// Per-run metrics, accumulated one step at a time while a run streams: nothing of the run's
// history is kept, so a sweep of a million runs holds no rows. One definition, used by the CLI's
// `run` summary and JSON record, by `sweep`, by the batch engine, by the GUI and by Python.
//
// The accumulator is fed every snapshot of a run in order, k = 0 (the initial state) to k = n
// (n = stepCount(duration, h)); on divergence the diverged snapshot is not fed. Definitions (the
// model document, core/MODEL.md, "Run metrics", states them with their units):
//   first_contact_s     time of the first sample in contact (penetration > 0); empty when never
//   peak_force_n        max |f| over the run
//   impact_peak_n       max |f| over samples with first_contact_s ≤ t ≤ first_contact_s + 0.5 s
//   final_force_n       |f| at the last sample
//   predicted_force_n   the series-spring estimate Kt·Ke/(Kt+Ke)·δref at the last sample, Kt and
//                       Ke along the wall's normal, δref = max(0, −n·(Pd − p_w)); 0 without a wall
//   final_error_n       final_force_n − predicted_force_n
//   overshoot_n         max over samples t ≥ first_contact_s of (|f(t)| − f_pred(t)), floored at 0
//   settling_time_s     from first contact, the time after which ||f| − f_pred| stays within
//                       max(0.02·f_pred, 0.05 N) for the rest of the run; empty when the last
//                       sample is outside that band, there was no contact, or the run diverged
//   contact_losses      contact-to-free transitions after first contact (bounces)
//   max_penetration_m   max δ over the run, floored at 0
//   out_of_reach_s      samples whose reference the reach clamp moved, times h
//                       (both durations in h's decimals: 5.4822 s, not 5.482200000000001)
//   max_tracking_error_m  max |X − Pr| over samples with t ≥ 0.5 s (Pr before the clamp); empty
//                       when the run has no such sample (it is shorter than 0.5 s)
// Where the words leave a choice, this is what the code does:
//   - "in contact" is the sample's contact flag (δ > 0 for the spring wall); contact_losses counts
//     samples in contact followed by one that is not, from first contact on.
//   - Kt along n is (nᵀ Kt⁻¹ n)⁻¹ = kx·ky / (nx²·ky + ny²·kx): at rest Kt e = f = −F n, so the
//     filter's compliance along n is nᵀ Kt⁻¹ n (kx along an X normal, ky along a Y one; 0 when an
//     axis the normal has a part along has no stiffness). With the impedance filter disabled
//     Pr = Pd, so the filter adds no compliance and the estimate is Ke·δref (Kt → ∞); a rigid wall
//     (Box2D) adds none either, so the estimate is Kt·δref (Ke → ∞); with neither the series
//     picture has no finite force, and the estimate is 0, as is Kt + Ke = 0. The stiffness is
//     stability.h's seriesStiffness, which the plots' dashed line uses too.
//   - settling_time_s = t_s − first_contact_s, t_s the time of the first sample of the last
//     unbroken run of in-band samples that reaches the end (0 when no sample after first contact
//     left the band). Samples out of contact after first contact count too.
//   - Time comparisons (the 0.5 s window, t ≥ 0.5 s) allow 1e-9 s, since t is k·h in floating
//     point.
//   - A diverged run's metrics are those of the samples up to the last finite one. A refused run
//     (the scenario failed validation) has no values: metricValue() gives NaN for every column and
//     the sweep CSV leaves them empty.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "implab/scenario.h"

namespace implab {

struct Snapshot;

// What the metrics read of one sample: the state at t_k as a Snapshot holds it (or a batch lane).
struct MetricSample {
  long step = 0;                                 // k
  double t = 0.0;                                // [s]
  Eigen::Vector2d x = Eigen::Vector2d::Zero();   // end effector X [m]
  Eigen::Vector2d pd = Eigen::Vector2d::Zero();  // desired Pd [m]
  Eigen::Vector2d pr = Eigen::Vector2d::Zero();  // modified Pr, before the reach clamp [m]
  Eigen::Vector2d f = Eigen::Vector2d::Zero();   // sensed force of the arm on its surroundings [N]
  double penetration = 0.0;                      // δ [m]
  bool contact = false;
  bool out_of_reach = false;
};

MetricSample metricSample(const Snapshot& s);

enum class RunStatus { kOk, kDiverged, kRefused };
const char* runStatusName(RunStatus s);  // "ok", "diverged", "refused"

struct RunMetrics {
  RunStatus status = RunStatus::kOk;
  std::string message;  // empty when ok
  std::optional<double> first_contact_s;
  double peak_force_n = 0.0;
  double impact_peak_n = 0.0;
  double final_force_n = 0.0;
  double predicted_force_n = 0.0;
  double final_error_n = 0.0;
  double overshoot_n = 0.0;
  std::optional<double> settling_time_s;
  long contact_losses = 0;
  double max_penetration_m = 0.0;
  double out_of_reach_s = 0.0;
  std::optional<double> max_tracking_error_m;
};

// The metric columns in the sweep CSV's order (after `status`, before `message`), with units.
struct MetricColumn {
  const char* name;  // e.g. "peak_force_n"
  const char* unit;  // e.g. "N"
  const char* help;  // one line
};
const std::vector<MetricColumn>& metricColumns();
// A metric by column name, as a number (NaN when empty, e.g. no contact); nullopt if unknown.
std::optional<double> metricValue(const RunMetrics& m, const std::string& name);

// What add() keeps between samples and finish() reads. The batch engine's lanes
// (core/src/batch/lane_metrics.cpp) apply add() to many runs at once in SIMD, with the same
// operations, and hand a run's state back through restore() for finish().
struct MetricsState {
  RunMetrics m;  // the figures so far (final_error_n, out_of_reach_s and settling: by finish())
  bool in_contact = false;
  long reach_samples = 0;
  bool settle_started = false;  // a sample after first contact was inside the band
  double settle_start_t = 0.0;  // first sample of the last unbroken in-band stretch [s]
  bool last_outside = false;    // the latest sample after first contact was outside the band
  // max |X − Pr| over the samples from kTrackingStart on; kNoTracking (below any norm) before the
  // first of them, so that a plain max accumulates it, here and in the lanes.
  static constexpr double kNoTracking = -1.0;
  double max_tracking = kNoTracking;
};

class MetricsAccumulator {
 public:
  // The definitions' constants: times compare with kTimeSlack [s] (t is k·h in floating point).
  static constexpr double kTimeSlack = 1e-9;
  static constexpr double kImpactWindow = 0.5;   // [s] after first contact
  static constexpr double kTrackingStart = 0.5;  // [s]
  static constexpr double kBandRelative = 0.02;
  static constexpr double kBandFloor = 0.05;  // [N]

  explicit MetricsAccumulator(const Scenario& sc);  // reads h, the wall and Kt along its normal
  // The parameters in force from the next sample on (a live change of Kt, Ke or the wall moves
  // f_pred from there); the figures so far are kept.
  void setParameters(const Scenario& sc);
  void add(const MetricSample& s);
  RunMetrics finish(RunStatus status = RunStatus::kOk, std::string message = {}) const;

  // f_pred = seriesStiffness() · max(0, −normal()·(Pd − wallPoint())), 0 when !hasWall().
  bool hasWall() const { return wall_; }
  const Eigen::Vector2d& normal() const { return n_; }
  const Eigen::Vector2d& wallPoint() const { return pw_; }
  double seriesStiffness() const { return k_series_; }  // Kt·Ke/(Kt+Ke) along n [N/m]
  const MetricsState& state() const { return st_; }
  void restore(const MetricsState& s) { st_ = s; }  // as if add() had been fed to reach s

 private:
  double predicted(const Eigen::Vector2d& pd) const;  // f_pred at this Pd [N]

  double h_ = 1e-4;
  bool wall_ = false;
  Eigen::Vector2d n_ = Eigen::Vector2d(-1.0, 0.0), pw_ = Eigen::Vector2d::Zero();
  double k_series_ = 0.0;
  MetricsState st_;
};

}  // namespace implab
