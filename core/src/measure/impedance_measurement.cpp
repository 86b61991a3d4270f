#include "implab/impedance_measurement.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "implab/run.h"
#include "implab/simulator.h"

namespace implab {

namespace {
void require(bool ok, const char* field, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream os;
  os << "measure: " << field << " = " << value << " is out of range (" << allowed << ")";
  throw ScenarioError(field, os.str());
}

void checkOptions(const MeasureOptions& o, double h) {
  require(o.axis == 0 || o.axis == 1, "axis", o.axis, "0 for X or 1 for Y");
  require(std::isfinite(o.amplitude) && o.amplitude > 0.0 && o.amplitude <= 1000.0, "amplitude",
          o.amplitude, "above 0 up to 1000 N");
  require(std::isfinite(o.start) && o.start >= 0.0 && o.start <= 100.0, "start", o.start,
          "0 to 100 s");
  require(std::isfinite(o.duration) && o.duration >= 1.0 && o.duration <= 600.0, "sweep duration",
          o.duration, "1 to 600 s");
  require(std::isfinite(o.f0) && o.f0 >= 0.001, "f0", o.f0, "at least 0.001 Hz");
  if (std::isfinite(o.f1) && !(o.f1 > o.f0)) {  // both named: either may be the one set
    std::ostringstream os;
    os << "measure: f0 = " << o.f0 << " Hz is not below f1 = " << o.f1
       << " Hz: the chirp sweeps up from f0 to f1";
    throw ScenarioError("f0", os.str());
  }
  const double nyquist_tenth = 0.05 / h;
  std::ostringstream f1_range;
  f1_range << "above f0 = " << o.f0 << " Hz, up to " << nyquist_tenth
           << " Hz: a tenth of the Nyquist frequency 1/(2 sim.step)";
  require(std::isfinite(o.f1) && o.f1 > o.f0 && o.f1 <= nyquist_tenth, "f1", o.f1, f1_range.str());
  require(std::isfinite(o.tail) && o.tail <= kMaxMeasureTailS, "tail", o.tail,
          "up to " + std::to_string(int(kMaxMeasureTailS)) + " s; < 0: automatic");
  require(o.points >= kMinMeasurePoints && o.points <= kMaxMeasurePoints, "points", o.points,
          std::to_string(kMinMeasurePoints) + " to " + std::to_string(kMaxMeasurePoints));
}
}  // namespace

ImpedanceMeasurement measureImpedance(const Scenario& sc, const MeasureOptions& opts) {
  validate(sc);
  checkOptions(opts, sc.sim.step);
  ImpedanceMeasurement m;
  const int ax = opts.axis;
  m.target_m = sc.impedance.mt(ax);
  m.target_d = sc.impedance.dt(ax);
  m.target_k = sc.impedance.kt(ax);

  // Free space, the desired point held where the scenario starts.
  Scenario s = sc;
  const Eigen::Vector2d p0 = Trajectory(sc.trajectory).sample(0.0).p;
  s.wall.enabled = false;
  s.trajectory.kind = TrajectoryKind::kHold;
  s.trajectory.x0 = p0(0);
  s.trajectory.y0 = p0(1);
  double tail = opts.tail;
  if (tail < 0.0) {
    const double decay = sc.impedance.enabled ? 2.0 * m.target_m / m.target_d : 1.0;  // [s]
    tail = std::clamp(8.0 * decay, 5.0, 40.0);
  }
  const double excitation = opts.probe == ProbeKind::kChirp ? opts.duration : 0.0;
  m.record = excitation + tail;
  s.sim.duration = opts.start + m.record;
  validate(s);
  m.scenario = s;

  ForceProbe& probe = m.probe;
  probe.kind = opts.probe;
  probe.direction = ax == 0 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(0.0, 1.0);
  probe.amplitude = opts.amplitude;
  probe.start = opts.start;
  probe.duration = opts.duration;
  probe.f0 = opts.f0;
  probe.f1 = opts.f1;

  Simulator sim(s);
  sim.setProbe(probe);
  const double h = s.sim.step;
  const long n = stepCount(s.sim.duration, h);
  // The record starts one step before the probe, at rest with F = 0, so that the probe's onset
  // (the whole of a step's ΔF) lies inside it.
  const long k_start = std::max(0L, static_cast<long>(std::llround(opts.start / h)) - 1);
  const Eigen::Vector2d d = probe.direction;

  ImpedanceFitter fitter;
  FrequencyResponse response(logFrequencies(opts.f0, opts.f1, opts.points), k_start * h, h);
  // A one-step delay: ẍ_k = (ẋ_{k+1} − ẋ_{k−1}) / 2h needs the next sample.
  double x0 = 0.0;
  double prev_v = 0.0, cur_v = 0.0, cur_x = 0.0, cur_f = 0.0;
  const long progress_every = std::max(1L, n / 100);
  long reach_steps = 0;  // of the record, with Pr clamped onto the reach limits
  auto sample = [&](const Snapshot& snap, double* x, double* v, double* f) {
    *x = d.dot(snap.x) - x0;
    *v = d.dot(snap.xd);
    *f = d.dot(probeForce(probe, snap.t));
  };
  for (long k = 0; k < n; ++k) {
    if (k == k_start) {
      x0 = d.dot(sim.snapshot().x);
      sample(sim.snapshot(), &cur_x, &cur_v, &cur_f);
      prev_v = cur_v;  // the arm is at rest before the probe: ẍ at the first sample from one side
    }
    if (!sim.step()) {
      m.diverged = true;
      m.message = sim.statusMessage();
      break;
    }
    if (k >= k_start) {
      reach_steps += sim.snapshot().out_of_reach;
      double nx, nv, nf;
      sample(sim.snapshot(), &nx, &nv, &nf);
      fitter.add(cur_f, cur_x, cur_v, (nv - prev_v) / (2.0 * h));
      response.add(nf - cur_f, nx - cur_x);
      prev_v = cur_v;
      cur_v = nv;
      cur_x = nx;
      cur_f = nf;
    }
    if (k % progress_every == 0) {
      if (opts.on_progress) opts.on_progress(double(k) / double(n));
      if (opts.cancelled && opts.cancelled()) {
        m.cancelled = true;
        return m;
      }
    }
  }
  m.out_of_reach_s = static_cast<double>(reach_steps) * h;  // as the run metrics count it
  if (m.diverged) return m;
  m.fit = fitter.fit();
  const std::vector<std::complex<double>> achieved = response.response();
  for (size_t i = 0; i < achieved.size(); ++i) {
    BodePoint p;
    p.frequency_hz = response.frequencies()[i];
    p.achieved = achieved[i];
    p.target = massSpringDamperAdmittance(m.target_m, m.target_d, m.target_k, p.frequency_hz);
    p.fitted = massSpringDamperAdmittance(m.fit.m, m.fit.d, m.fit.k, p.frequency_hz);
    m.bode.push_back(p);
  }
  if (opts.on_progress) opts.on_progress(1.0);
  return m;
}

std::string measurementWarning(const ImpedanceMeasurement& m) {
  if (!(m.out_of_reach_s > 0.0)) return {};
  std::ostringstream os;
  os.precision(4);
  os << "the probe pushed the reference beyond the arm's reach for " << m.out_of_reach_s
     << " s of the " << m.record
     << " s record: the fit describes the reach limit, not the target impedance (lower the "
        "amplitude)";
  return os.str();
}

}  // namespace implab
