#include "implab/reference_comparison.h"

#include <cmath>

#include "implab/simulator.h"

namespace implab {

double runValue(const Snapshot& s, RefQuantity q) {
  switch (q) {
    case RefQuantity::kX: return s.x(0);
    case RefQuantity::kY: return s.x(1);
    case RefQuantity::kFx: return s.f(0);
    case RefQuantity::kFy: return s.f(1);
  }
  return 0.0;
}

ReferenceComparison::ReferenceComparison(ReferenceCurve ref) : ref_(std::move(ref)) { restart(); }

void ReferenceComparison::restart() {
  next_ = 0;
  have_prev_ = false;
  acc_.assign(ref_.quantities.size(), {});
}

void ReferenceComparison::compare(size_t j, const std::array<double, kRefQuantities>& run) {
  for (size_t c = 0; c < ref_.quantities.size(); ++c) {
    const double err = run[static_cast<int>(ref_.quantities[c])] - ref_.values[c][j];
    Accumulator& a = acc_[c];
    ++a.n;
    a.sum_sq += err * err;
    if (std::abs(err) > a.max || a.n == 1) {
      a.max = std::abs(err);
      a.t_max = ref_.t[j];
    }
  }
}

void ReferenceComparison::add(const Snapshot& s) {
  std::array<double, kRefQuantities> v;
  for (int q = 0; q < kRefQuantities; ++q) v[q] = runValue(s, RefQuantity(q));
  const size_t n = ref_.t.size();
  if (!have_prev_) {  // the run's first sample: reference times before it are outside its span
    while (next_ < n && ref_.t[next_] < s.t) ++next_;
    if (next_ < n && ref_.t[next_] == s.t) compare(next_++, v);
  } else {  // reference times in (t_prev, t]: linear interpolation between the two samples
    const double span = s.t - t_prev_;
    for (; next_ < n && ref_.t[next_] <= s.t; ++next_) {
      const double w = (ref_.t[next_] - t_prev_) / span;
      std::array<double, kRefQuantities> at;
      for (int q = 0; q < kRefQuantities; ++q) at[q] = prev_[q] + w * (v[q] - prev_[q]);
      compare(next_, at);
    }
  }
  have_prev_ = true;
  t_prev_ = s.t;
  prev_ = v;
}

std::vector<ColumnError> ReferenceComparison::errors() const {
  std::vector<ColumnError> out;
  for (size_t c = 0; c < ref_.quantities.size(); ++c) {
    const Accumulator& a = acc_[c];
    ColumnError e;
    e.quantity = ref_.quantities[c];
    e.samples = a.n;
    e.rms = a.n > 0 ? std::sqrt(a.sum_sq / double(a.n)) : 0.0;
    e.max = a.max;
    e.t_max = a.t_max;
    out.push_back(e);
  }
  return out;
}

}  // namespace implab
