#include "implab/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "implab/simulator.h"
#include "implab/stability.h"
#include "implab/wall.h"

namespace implab {

MetricSample metricSample(const Snapshot& s) {
  MetricSample m;
  m.step = s.step;
  m.t = s.t;
  m.x = s.x;
  m.pd = s.pd;
  m.pr = s.pr;
  m.f = s.f;
  m.penetration = s.penetration;
  m.contact = s.contact;
  m.out_of_reach = s.out_of_reach;
  return m;
}

const char* runStatusName(RunStatus s) {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kRefused: return "refused";
  }
  return "ok";
}

const std::vector<MetricColumn>& metricColumns() {
  static const std::vector<MetricColumn> columns = {
      {"first_contact_s", "s", "time of the first sample in contact (empty when never)"},
      {"peak_force_n", "N", "max |f| over the run"},
      {"impact_peak_n", "N", "max |f| within 0.5 s after first contact"},
      {"final_force_n", "N", "|f| at the last sample"},
      {"predicted_force_n", "N", "series-spring estimate Kt·Ke/(Kt+Ke)·δref at the last sample"},
      {"final_error_n", "N", "final_force_n − predicted_force_n"},
      {"overshoot_n", "N", "max of |f| − f_pred after first contact, floored at 0"},
      {"settling_time_s", "s",
       "from first contact until ||f| − f_pred| stays within max(2 %, 0.05 N) (empty: never, or "
       "diverged)"},
      {"contact_losses", "", "contact-to-free transitions after first contact"},
      {"max_penetration_m", "m", "max penetration δ, floored at 0"},
      {"out_of_reach_s", "s", "time the reach clamp moved the reference"},
      {"max_tracking_error_m", "m", "max |X − Pr| from t = 0.5 s on (empty: shorter run)"},
  };
  return columns;
}

std::optional<double> metricValue(const RunMetrics& m, const std::string& name) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool refused = m.status == RunStatus::kRefused;  // a refused run has no values at all
  auto v = [&](double x) { return refused ? nan : x; };
  auto opt = [&](const std::optional<double>& x) { return refused || !x ? nan : *x; };
  if (name == "first_contact_s") return opt(m.first_contact_s);
  if (name == "peak_force_n") return v(m.peak_force_n);
  if (name == "impact_peak_n") return v(m.impact_peak_n);
  if (name == "final_force_n") return v(m.final_force_n);
  if (name == "predicted_force_n") return v(m.predicted_force_n);
  if (name == "final_error_n") return v(m.final_error_n);
  if (name == "overshoot_n") return v(m.overshoot_n);
  if (name == "settling_time_s") return opt(m.settling_time_s);
  if (name == "contact_losses") return v(static_cast<double>(m.contact_losses));
  if (name == "max_penetration_m") return v(m.max_penetration_m);
  if (name == "out_of_reach_s") return v(m.out_of_reach_s);
  if (name == "max_tracking_error_m") return opt(m.max_tracking_error_m);
  return std::nullopt;
}

MetricsAccumulator::MetricsAccumulator(const Scenario& sc) { setParameters(sc); }

void MetricsAccumulator::setParameters(const Scenario& sc) {
  h_ = sc.sim.step;
  wall_ = sc.wall.enabled;
  k_series_ = implab::seriesStiffness(sc);  // stability.h: the one definition, the plots use it
  if (!wall_) return;
  n_ = wallNormal(sc.wall.normal_deg);
  pw_ = Eigen::Vector2d(sc.wall.x, sc.wall.y);
}

double MetricsAccumulator::predicted(const Eigen::Vector2d& pd) const {
  if (!wall_) return 0.0;
  return k_series_ * std::max(0.0, -n_.dot(pd - pw_));
}

void MetricsAccumulator::add(const MetricSample& s) {
  const double f = s.f.norm();
  const double f_pred = predicted(s.pd);
  RunMetrics& m = st_.m;

  m.peak_force_n = std::max(m.peak_force_n, f);
  m.final_force_n = f;
  m.predicted_force_n = f_pred;
  m.max_penetration_m = std::max(m.max_penetration_m, s.penetration);
  if (s.out_of_reach) ++st_.reach_samples;
  if (s.t >= kTrackingStart - kTimeSlack)
    st_.max_tracking = std::max(st_.max_tracking, (s.x - s.pr).norm());

  if (!m.first_contact_s && s.contact) m.first_contact_s = s.t;
  if (m.first_contact_s) {
    const double t_c = *m.first_contact_s;
    if (s.t - t_c <= kImpactWindow + kTimeSlack) m.impact_peak_n = std::max(m.impact_peak_n, f);
    m.overshoot_n = std::max(m.overshoot_n, f - f_pred);
    if (st_.in_contact && !s.contact) ++m.contact_losses;
    // Settling: remember where the last unbroken in-band stretch began.
    const bool inside = std::abs(f - f_pred) <= std::max(kBandRelative * f_pred, kBandFloor);
    if (!inside) {
      st_.last_outside = true;
    } else if (st_.last_outside || !st_.settle_started) {
      st_.settle_start_t = s.t;
      st_.settle_started = true;
      st_.last_outside = false;
    }
  }
  st_.in_contact = s.contact;
}

RunMetrics MetricsAccumulator::finish(RunStatus status, std::string message) const {
  RunMetrics r = st_.m;
  r.status = status;
  r.message = std::move(message);
  r.final_error_n = r.final_force_n - r.predicted_force_n;
  // Durations as the decimals of the step grid they are multiples of (4.7411 s, not the
  // 4.741099999999999 that the difference of two sample times gives), as the rows' t is.
  const int decimals = stepDecimals(h_);
  r.out_of_reach_s = onDecimalGrid(static_cast<double>(st_.reach_samples) * h_, decimals);
  r.settling_time_s.reset();
  r.max_tracking_error_m.reset();
  if (st_.max_tracking != MetricsState::kNoTracking) r.max_tracking_error_m = st_.max_tracking;
  // A diverged run has no rest of the run to stay in the band: it has not settled.
  if (status == RunStatus::kOk && r.first_contact_s && st_.settle_started && !st_.last_outside)
    r.settling_time_s = onDecimalGrid(st_.settle_start_t - *r.first_contact_s, decimals);
  return r;
}

}  // namespace implab
