// The run metrics of every lane, fed one sample per step in SIMD across lanes: MetricsAccumulator::
// add() (core/src/sweep/metrics.cpp, the one definition) applied to many runs at once, with the
// same operations in the same order (products, sums, sqrt, comparisons and selections, all exact
// in IEEE arithmetic and compiled with -ffp-contract=off), so a lane's figures have the bits the
// accumulator would give; MetricsAccumulator::finish() then turns them into the run's metrics.
// std::max(a, b) is (a < b) ? b : a, which keeps a when b is NaN: the selections below do the same.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batch/lane_metrics.cpp"
#include "batch/lane_metrics.h"

#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "batch/lane_arrays.h"

HWY_BEFORE_NAMESPACE();
namespace implab::batch::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

HWY_INLINE V max(V a, V b) { return hn::IfThenElse(hn::Lt(a, b), b, a); }  // std::max(a, b)

// Lanes [i, i + Lanes) of field f; a store keeps the old value where `feed` is false.
struct Block {
  LaneArrays& a;
  size_t i;
  M feed;
  HWY_INLINE V operator()(Field f) const { return hn::Load(D(), a[f] + i); }
  HWY_INLINE void set(Field f, V v) const {
    double* p = a[f] + i;
    hn::Store(hn::IfThenElse(feed, v, hn::Load(D(), p)), D(), p);
  }
};

void FeedLaneMetrics(LaneArrays& a) {
  const D d;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const V track_from =
      hn::Set(d, MetricsAccumulator::kTrackingStart - MetricsAccumulator::kTimeSlack);
  const V impact_to =
      hn::Set(d, MetricsAccumulator::kImpactWindow + MetricsAccumulator::kTimeSlack);
  const V band_rel = hn::Set(d, MetricsAccumulator::kBandRelative);
  const V band_floor = hn::Set(d, MetricsAccumulator::kBandFloor);
  for (size_t i = 0; i < a.lanes(); i += hn::Lanes(d)) {
    // Active lanes that have been evaluated (a fresh lane has not: its fields are not a sample).
    const M feed = hn::AndNot(hn::Ne(hn::Load(d, a[kFresh] + i), zero),
                              hn::Ne(hn::Load(d, a[kActive] + i), zero));
    if (hn::AllFalse(d, feed)) continue;
    const Block ld{a, i, feed};
    const V t = ld(kTime);
    const V f1 = ld(kF1), f2 = ld(kF2);
    const V f = hn::Sqrt(f1 * f1 + f2 * f2);  // s.f.norm()
    // predicted(): k_series · max(0, −n·(Pd − p_w)), 0 without a wall.
    const V dot = ld(kMN1) * (ld(kPd1) - ld(kMPw1)) + ld(kMN2) * (ld(kPd2) - ld(kMPw2));
    const V f_pred =
        hn::IfThenElseZero(hn::Ne(ld(kMWall), zero), ld(kMKSeries) * max(zero, hn::Neg(dot)));
    ld.set(kMPeak, max(ld(kMPeak), f));
    ld.set(kMFinal, f);
    ld.set(kMPredicted, f_pred);
    ld.set(kMMaxPen, max(ld(kMMaxPen), ld(kPen)));
    ld.set(kMReach, ld(kMReach) + hn::IfThenElseZero(hn::Ne(ld(kOutOfReach), zero), one));
    {
      const V e1 = ld(kX1) - ld(kPr1), e2 = ld(kX2) - ld(kPr2);
      const V track = hn::Sqrt(e1 * e1 + e2 * e2);  // (s.x − s.pr).norm()
      const V old = ld(kMMaxTrack);
      ld.set(kMMaxTrack, hn::IfThenElse(hn::Ge(t, track_from), max(old, track), old));
    }
    const M contact = hn::Ne(ld(kContact), zero);
    const M had_contact = hn::Ne(ld(kMHasContact), zero);
    const M first = hn::AndNot(had_contact, contact);
    const V t_c = hn::IfThenElse(first, t, ld(kMFirstContact));
    ld.set(kMFirstContact, t_c);
    const M after = hn::Or(had_contact, first);  // first_contact_s is set
    ld.set(kMHasContact, hn::IfThenElseZero(after, one));
    const V impact = ld(kMImpact);
    ld.set(kMImpact,
           hn::IfThenElse(hn::And(after, hn::Le(t - t_c, impact_to)), max(impact, f), impact));
    const V overshoot = ld(kMOvershoot);
    ld.set(kMOvershoot, hn::IfThenElse(after, max(overshoot, f - f_pred), overshoot));
    const M was_in_contact = hn::Ne(ld(kMInContact), zero);
    const M lost = hn::And(after, hn::AndNot(contact, was_in_contact));
    ld.set(kMLosses, ld(kMLosses) + hn::IfThenElseZero(lost, one));
    // Settling: where the last unbroken in-band stretch began.
    const V band = max(band_rel * f_pred, band_floor);
    const M inside = hn::Le(hn::Abs(f - f_pred), band);
    const M last_outside = hn::Ne(ld(kMLastOutside), zero);
    const M started = hn::Ne(ld(kMSettleStarted), zero);
    const M restart = hn::And(hn::And(after, inside), hn::Or(last_outside, hn::Not(started)));
    // Outside now (after first contact), or outside before and not restarted.
    const M outside = hn::Or(hn::AndNot(inside, after), hn::AndNot(restart, last_outside));
    ld.set(kMLastOutside, hn::IfThenElseZero(outside, one));
    ld.set(kMSettleStarted, hn::IfThenElseZero(hn::Or(started, restart), one));
    ld.set(kMSettleStartT, hn::IfThenElse(restart, t, ld(kMSettleStartT)));
    ld.set(kMInContact, hn::IfThenElseZero(contact, one));
  }
}

}  // namespace implab::batch::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace implab::batch {
HWY_EXPORT(FeedLaneMetrics);
void feedLaneMetrics(LaneArrays& a) { HWY_DYNAMIC_DISPATCH(FeedLaneMetrics)(a); }

void loadLaneMetrics(LaneArrays& a, std::size_t lane, const MetricsAccumulator& acc) {
  for (Field f :
       {kMHasContact, kMFirstContact, kMPeak, kMImpact, kMFinal, kMPredicted, kMOvershoot, kMLosses,
        kMMaxPen, kMReach, kMMaxTrack, kMInContact, kMSettleStarted, kMSettleStartT, kMLastOutside})
    a.at(f, lane) = 0.0;
  a.at(kMMaxTrack, lane) = MetricsState::kNoTracking;
  a.at(kMWall, lane) = acc.hasWall() ? 1.0 : 0.0;
  a.at(kMN1, lane) = acc.normal()(0), a.at(kMN2, lane) = acc.normal()(1);
  a.at(kMPw1, lane) = acc.wallPoint()(0), a.at(kMPw2, lane) = acc.wallPoint()(1);
  a.at(kMKSeries, lane) = acc.seriesStiffness();
}

MetricsState laneMetricsState(const LaneArrays& a, std::size_t lane) {
  MetricsState s;
  if (a.at(kMHasContact, lane) != 0.0) s.m.first_contact_s = a.at(kMFirstContact, lane);
  s.m.peak_force_n = a.at(kMPeak, lane);
  s.m.impact_peak_n = a.at(kMImpact, lane);
  s.m.final_force_n = a.at(kMFinal, lane);
  s.m.predicted_force_n = a.at(kMPredicted, lane);
  s.m.overshoot_n = a.at(kMOvershoot, lane);
  s.m.contact_losses = static_cast<long>(a.at(kMLosses, lane));
  s.m.max_penetration_m = a.at(kMMaxPen, lane);
  s.max_tracking = a.at(kMMaxTrack, lane);
  s.reach_samples = static_cast<long>(a.at(kMReach, lane));
  s.in_contact = a.at(kMInContact, lane) != 0.0;
  s.settle_started = a.at(kMSettleStarted, lane) != 0.0;
  s.settle_start_t = a.at(kMSettleStartT, lane);
  s.last_outside = a.at(kMLastOutside, lane) != 0.0;
  return s;
}
}  // namespace implab::batch
#endif
