// What impedance did the closed loop achieve? A known force probe (force_probe.h) pushes the end
// effector in free space, and the response is read two ways:
//
// 1. A least-squares fit of a mass-spring-damper along the probe's axis d:
//      F(t) = M̂ ẍ(t) + D̂ ẋ(t) + K̂ x(t)
//    F = dᵀF_probe the applied force [N], x = dᵀ(X − X₀) the end effector's displacement from
//    its position X₀ at the probe's start [m], ẋ = dᵀẊ, ẍ the central difference of ẋ at full
//    step resolution. r² = 1 − Σ(F − F̂)² / ΣF² (about zero, not the mean: a step's F is
//    constant, and a chirp's mean is zero anyway). The target is Mt, Dt, Kt of that axis
//    (why the filter's law Mt ë + Dt ė + Kt e = f with f = −F and x = −e gives F = Mt ẍ + ...).
// 2. The empirical frequency response (what reveals a soft inner loop or nonlinearity), by DFT
//    of the simulated record at each frequency, at full step resolution:
//      H(ω) = Σ_n Δx_n e^{−iωt_n} / Σ_n ΔF_n e^{−iωt_n}   [m/N]
//    with Δ the first difference; the ratio of the transforms of ẋ and Ḟ equals X(ω)/F(ω) and
//    stays defined for a step probe (whose Ḟ is an impulse), provided the record is long enough
//    for the response to die out (the tail). Beside it the target 1/(Mt s² + Dt s + Kt) and the
//    fitted 1/(M̂ s² + D̂ s + K̂) at s = iω.
//
// The measurement runs a copy of the scenario with the wall disabled and Pd held at Pd(0).
#pragma once

#include <complex>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "implab/force_probe.h"
#include "implab/scenario.h"

namespace implab {

struct ImpedanceFit {
  double m = 0.0, d = 0.0, k = 0.0;  // M̂ [kg], D̂ [N·s/m], K̂ [N/m]
  double r2 = 0.0;
  long samples = 0;
};

// Streams samples into the normal equations of F = M a + D v + K x (nothing is stored).
class ImpedanceFitter {
 public:
  void add(double force, double x, double v, double a);
  // Throws std::runtime_error when the data cannot determine the three parameters.
  ImpedanceFit fit() const;

 private:
  double ata_[3][3] = {};  // Σ φφᵀ with φ = (a, v, x)
  double atb_[3] = {};     // Σ φ F
  double sum_ff_ = 0.0;
  long n_ = 0;
};

// 1 / (m s² + d s + k) at s = i 2π f [m/N].
std::complex<double> massSpringDamperAdmittance(double m, double d, double k, double f_hz);
// n frequencies from f0 to f1, evenly spaced on a log scale [Hz].
std::vector<double> logFrequencies(double f0, double f1, int n);

// Accumulates Σ Δx e^{−iωt}, Σ ΔF e^{−iωt} for a set of frequencies (nothing is stored).
class FrequencyResponse {
 public:
  FrequencyResponse(std::vector<double> frequencies_hz, double t0, double h);
  // The differences over the step from t0 + n h to t0 + (n + 1) h, n = 0, 1, 2, ... in order.
  void add(double dforce, double dx);
  std::vector<std::complex<double>> response() const;  // H [m/N] per frequency
  const std::vector<double>& frequencies() const { return freq_; }

 private:
  std::vector<double> freq_;
  double t0_, h_;
  long n_ = 0;
  std::vector<std::complex<double>> phasor_, step_, sum_x_, sum_f_;
};

// The limits of MeasureOptions' tail and points, for the checks and the CLI's options.
constexpr double kMaxMeasureTailS = 600.0;
constexpr int kMinMeasurePoints = 2, kMaxMeasurePoints = 10000;

struct MeasureOptions {
  int axis = 0;  // 0: X, 1: Y
  ProbeKind probe = ProbeKind::kChirp;
  double amplitude = 0.2;      // [N]
  double start = 0.5;          // probe start after the run begins [s]
  double duration = 30.0;      // chirp sweep [s]
  double f0 = 0.1, f1 = 50.0;  // chirp band [Hz]
  double tail = -1.0;          // record after the sweep (after the step for a step) [s];
                               // < 0: 8·2Mt/Dt of the axis (8 decay times), 5 to 40 s
  int points = 120;            // Bode frequencies, log-spaced over [f0, f1]
  std::function<void(double fraction)> on_progress;  // now and then, 0..1
  std::function<bool()> cancelled;                   // polled now and then; true stops it
};

struct BodePoint {
  double frequency_hz = 0.0;
  std::complex<double> achieved, target, fitted;  // [m/N]
};

struct ImpedanceMeasurement {
  bool cancelled = false;
  bool diverged = false;
  std::string message;  // the divergence, when there is one
  Scenario scenario;    // the scenario as measured (wall off, Pd held)
  ForceProbe probe;     // the probe as applied
  double record = 0.0;  // length of the record from the probe's start [s]
  double target_m = 0.0, target_d = 0.0, target_k = 0.0;  // Mt, Dt, Kt of the axis
  ImpedanceFit fit;
  std::vector<BodePoint> bode;
  double out_of_reach_s = 0.0;  // how long the record's Pr lay beyond the arm's reach [s]
};

// What the user must be told about a measurement that ran: empty when nothing, else a sentence
// (the probe pushed the reference beyond the reach: the fit describes the clamp, not the target
// impedance). The CLI and the dialog print this one text.
std::string measurementWarning(const ImpedanceMeasurement& m);

// Throws ScenarioError for bad options (naming the option) or an invalid scenario.
ImpedanceMeasurement measureImpedance(const Scenario& sc, const MeasureOptions& opts);

// ---------------------------------------------------------------------------------------------
// Output, shared by the CLI and the GUI.

// The Bode data: frequency_hz, achieved_mag_m_per_n, achieved_phase_deg, target_mag_m_per_n,
// target_phase_deg, fitted_mag_m_per_n, fitted_phase_deg (phase in (−360, 0], unwrapped from 0).
std::string bodeCsv(const ImpedanceMeasurement& m);
// The JSON record beside the CSV: the scenario as measured, the probe's settings, the target and
// "fit": {"axis": "x", "m", "d", "k", "r2"} in SI units.
nlohmann::ordered_json measurementRecord(const ImpedanceMeasurement& m,
                                         const std::string& csv_name);
// Writes the Bode CSV to csv_path and the record beside it (recordPathBeside: FILE.csv → FILE.json,
// and no record beside a FIFO, a device or standard output), the record first so the CSV never
// stands without its settings, each through writeFileAtomically. What `impedance-lab-cli measure
// --out` and the GUI's Export write. Throws std::runtime_error when a file cannot be written (an
// earlier file of that name stays).
void writeMeasurement(const std::string& csv_path, const ImpedanceMeasurement& m);

}  // namespace implab
