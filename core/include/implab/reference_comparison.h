// The error of a run against a reference curve (reference_curve.h), streamed.
//
// The run is evaluated at each reference time t_j inside its span by linear interpolation between
// the two run samples around it, at full step resolution (feed add() every step); the run is not
// stored. Per reference column c, over the N_c reference times inside the run's span:
//   error_j = run(t_j) − ref(t_j),  RMS = √(Σ error_j² / N_c),  max = max |error_j| at t_max.
// A GUI can feed it the live run's snapshots and read errors() at any time.
#pragma once

#include <array>
#include <vector>

#include "implab/reference_curve.h"

namespace implab {

struct Snapshot;

struct ColumnError {
  RefQuantity quantity = RefQuantity::kX;
  long samples = 0;    // reference times compared
  double rms = 0.0;    // [m] or [N]
  double max = 0.0;    // max |error| [m] or [N]
  double t_max = 0.0;  // time of the max [s]
};

class ReferenceComparison {
 public:
  explicit ReferenceComparison(ReferenceCurve ref);
  // The run's snapshots in order of time, every step (k = 0 included).
  void add(const Snapshot& s);
  // Back to before the first snapshot (a run restarted).
  void restart();
  std::vector<ColumnError> errors() const;
  const ReferenceCurve& reference() const { return ref_; }

 private:
  struct Accumulator {
    long n = 0;
    double sum_sq = 0.0, max = 0.0, t_max = 0.0;
  };
  void compare(size_t j, const std::array<double, kRefQuantities>& run);

  ReferenceCurve ref_;
  size_t next_ = 0;  // first reference time not yet compared
  bool have_prev_ = false;
  double t_prev_ = 0.0;
  std::array<double, kRefQuantities> prev_{};
  std::vector<Accumulator> acc_;
};

// The run's value of a reference quantity in a snapshot: X, Y [m] or f [N].
double runValue(const Snapshot& s, RefQuantity q);

}  // namespace implab
