// The time-ordered buffers behind a live time plot, and the min/max decimation that draws them:
// one mechanism for the plot panel's and the energy plot's live curves, their previous branch, the
// kept runs and the reference curve.
//   PlotBuffers   the last N seconds at full rate, the whole run at a coarser rate (halved again
//                 whenever full; with a Peak, each period's extremes of it), and the previous
//                 branch of the timeline.
//   shownSpan     the span a chart shows: the whole run, or a window that follows the data or the
//                 cursor.
//   forEachBucket buckets of equal time counted from t0, so that a chart shows about two points per
//                 pixel column; minMaxIn and appendMinMax give a bucket's minimum and maximum as
//                 exact samples in time order, so peaks (impacts, bursts) are never decimated away.
#pragma once

#include <QList>
#include <QPointF>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <initializer_list>
#include <iterator>
#include <optional>
#include <type_traits>
#include <utility>

namespace implab::ui {

// Buckets per series and frame, each giving its min and max: about two points per pixel column of a
// chart, which is all a screen can show; Qt Charts' cost grows with the points it strokes.
constexpr int kPlotBuckets = 300;

// Peak: a functor giving the value whose extremes the whole run keeps (the plot panel's |f|), or
// void to keep one point per period. With a Peak, each period of the whole run keeps two exact
// samples in time order, its lowest and its highest Peak (the one sample twice while the period has
// one), and a thinning merges two periods into the lowest and highest of their four: an impact
// between two periods' first samples still shows in the whole run.
template <class Point, class Peak = void>
struct PlotBuffers {
  std::deque<Point> recent, whole, previous;
  double whole_period = 0.01;  // [s] between whole-run periods

  // One sample, in time order: always into the recent buffer; into the whole run's when a period
  // has passed since its last period began (with a Peak: else as the period's new extreme).
  void push(const Point& p) {
    recent.push_back(p);
    const bool new_period = whole.empty() || p.t >= period_start_ + whole_period - 1e-9;
    if (new_period) period_start_ = p.t;
    if constexpr (std::is_void_v<Peak>) {
      if (new_period) whole.push_back(p);
    } else if (new_period) {
      whole.push_back(p);
      whole.push_back(p);
    } else {
      const Point a = whole[whole.size() - 2], b = whole.back();
      whole.pop_back();
      whole.pop_back();
      appendExtremes({a, b, p});
    }
  }
  // After a batch: the recent buffer keeps its last `recent_seconds`; a full whole-run buffer keeps
  // every other period and samples half as often from then on.
  void bound(double recent_seconds, size_t max_whole) {
    while (!recent.empty() && recent.back().t - recent.front().t > recent_seconds)
      recent.pop_front();
    if (whole.size() > max_whole) {
      std::deque<Point> all;
      all.swap(whole);
      if constexpr (std::is_void_v<Peak>) {
        for (size_t i = 0; i < all.size(); i += 2) whole.push_back(all[i]);
        period_start_ = whole.back().t;
      } else {
        for (size_t i = 0; i < all.size(); i += 4) {
          const size_t n = std::min<size_t>(4, all.size() - i);
          if (n < 4) {  // the last period alone
            for (size_t j = 0; j < n; ++j) whole.push_back(all[i + j]);
            continue;
          }
          appendExtremes({all[i], all[i + 1], all[i + 2], all[i + 3]});
        }
      }
      whole_period *= 2;
    }
  }
  // The buffer a view from t0 on draws from: the full-rate one where it reaches back to t0, else
  // the whole run's (a point every whole_period).
  const std::deque<Point>& sourceFor(double t0) const {
    if (recent.empty() || whole.empty()) return recent;
    // Before the run's first row (a view panned left of t = 0) the recent buffer still has all.
    const bool covers = recent.front().t <= std::max(t0, whole.front().t) + 1e-9;
    return covers ? recent : whole;
  }
  // The rows' period when a view of [t0, t1] in `buckets` buckets is finer than the rows it draws
  // from (only the whole run's can be); 0 when it is not.
  double coarseFor(double t0, double t1, int buckets) const {
    const bool coarse = &sourceFor(t0) == &whole && whole_period > (t1 - t0) / buckets;
    return coarse ? whole_period : 0.0;
  }
  // The run itself forgotten (a reset); the previous branch is the caller's to clear.
  void clearRun() {
    recent.clear();
    whole.clear();
    whole_period = 0.01;
  }
  // The finest buffer that holds the whole run: the full-rate one while it reaches back to the
  // run's first row (the first 120 s), else the whole run's.
  const std::deque<Point>& wholeRun() const {
    return whole.empty() ? recent : sourceFor(whole.front().t);
  }
  // A branch of the timeline at t: the recent points after t become the previous branch (replacing
  // the one before) and the whole run's after t are dropped. Returns false, and keeps the previous
  // branch as it was, when nothing came after t.
  bool branchAt(double t) {
    std::deque<Point> abandoned;
    while (!recent.empty() && recent.back().t > t) {
      abandoned.push_front(recent.back());
      recent.pop_back();
    }
    while (!whole.empty() && whole.back().t > t) whole.pop_back();
    if constexpr (!std::is_void_v<Peak>) {
      if (whole.size() % 2 == 1) whole.push_back(whole.back());  // a period is two samples
    }
    if (!whole.empty()) period_start_ = whole.back().t;
    if (abandoned.empty()) return false;
    previous.swap(abandoned);
    return true;
  }

 private:
  // The lowest and the highest Peak of pts (the first of equals), appended in time order.
  void appendExtremes(std::initializer_list<Point> pts) {
    const Point* lo = pts.begin();
    const Point* hi = pts.begin();
    for (const Point& q : pts) {
      if (Peak{}(q) < Peak{}(*lo)) lo = &q;
      if (Peak{}(q) > Peak{}(*hi)) hi = &q;
    }
    if (hi->t < lo->t) std::swap(lo, hi);
    whole.push_back(*lo);
    whole.push_back(*hi);
  }
  double period_start_ = 0.0;  // [s] when the whole run's last period began
};

// The time span a chart shows of pts (not empty): the whole of it, or the last window_s seconds;
// a cursor scrubbed back beyond that window moves the window to show it.
template <class Point>
std::pair<double, double> shownSpan(const std::deque<Point>& pts, bool whole_run, double window_s,
                                    std::optional<double> cursor_t) {
  double t1 = pts.back().t;
  if (!whole_run && cursor_t && *cursor_t < t1 - 0.9 * window_s)
    t1 = std::max(pts.front().t + window_s, *cursor_t + 0.5 * window_s);
  const double t0 = whole_run ? pts.front().t : std::max(pts.front().t, t1 - window_s);
  return {t0, std::max(t1, t0 + 1e-3)};
}

// A buffered point's time [s] (every point type here has its time in `t`).
inline constexpr auto pointTime = [](const auto& p) { return p.t; };

// The first point of the time-ordered pts at or after t, and the first after t.
template <class Points>
auto firstAtOrAfter(const Points& pts, double t) {
  return std::lower_bound(pts.begin(), pts.end(), t,
                          [](const auto& p, double x) { return p.t < x; });
}
template <class Points>
auto firstAfter(const Points& pts, double t) {
  return std::upper_bound(pts.begin(), pts.end(), t,
                          [](double x, const auto& p) { return x < p.t; });
}

// The time-ordered elements [first, last) in buckets of equal time `width` counted from t0: a
// bucket runs from its first element to the last one before the next multiple of width beyond it,
// and holds at least one element whatever the round-off at its edge. fn(begin, end) is called for
// each bucket in time order; it returns false to stop.
template <class It, class TimeOf, class Fn>
void forEachBucket(It first, It last, double t0, double width, TimeOf time, Fn&& fn) {
  while (first != last) {
    const double end = t0 + (std::floor((time(*first) - t0) / width) + 1) * width;
    It stop = std::next(first);
    while (stop != last && time(*stop) < end) ++stop;
    if (!fn(first, stop)) return;
    first = stop;
  }
}

// The first minimum and the first maximum of value over [begin, end) (not empty).
template <class It, class ValueOf>
std::pair<It, It> minMaxIn(It begin, It end, ValueOf value) {
  It lo = begin, hi = begin;
  for (It p = begin; p != end; ++p) {
    if (value(*p) < value(*lo)) lo = p;
    if (value(*p) > value(*hi)) hi = p;
  }
  return {lo, hi};
}

// A bucket's minimum and maximum appended to out as exact samples, the earlier first (one point
// when they are the same element); [*lo, *hi] widened to include them.
template <class It, class TimeOf, class ValueOf>
void appendMinMax(It begin, It end, TimeOf time, ValueOf value, QList<QPointF>* out, double* lo,
                  double* hi) {
  auto [a, b] = minMaxIn(begin, end, value);
  *lo = std::min(*lo, double(value(*a)));
  *hi = std::max(*hi, double(value(*b)));
  if (std::distance(a, b) < 0) std::swap(a, b);
  out->append({double(time(*a)), double(value(*a))});
  if (a != b) out->append({double(time(*b)), double(value(*b))});
}

}  // namespace implab::ui
