#include <charconv>
#include <cmath>
#include <filesystem>

#include "implab/atomic_file.h"
#include "implab/csv_text.h"
#include "implab/impedance_measurement.h"
#include "implab/run_log.h"
#include "implab/scenario_io.h"

namespace implab {

namespace {
void put(std::string* out, double v, char end) {
  appendNumber(out, v);
  out->push_back(end);
}

// Phase of an admittance in degrees, kept continuous along the frequencies (a second-order
// admittance goes from 0 to −180°; the inner loop adds lag beyond).
class PhaseUnwrapper {
 public:
  double operator()(std::complex<double> z) {
    double p = std::arg(z) * (180.0 / M_PI);
    if (have_) {
      while (p - last_ > 180.0) p -= 360.0;
      while (p - last_ < -180.0) p += 360.0;
    } else if (p > 0.0 && p > 90.0) {
      p -= 360.0;
    }
    have_ = true;
    last_ = p;
    return p;
  }

 private:
  bool have_ = false;
  double last_ = 0.0;
};

const char* probeName(ProbeKind k) {
  return k == ProbeKind::kChirp ? "chirp" : k == ProbeKind::kStep ? "step" : "none";
}
}  // namespace

std::string bodeCsv(const ImpedanceMeasurement& m) {
  std::string out =
      "frequency_hz,achieved_mag_m_per_n,achieved_phase_deg,target_mag_m_per_n,target_phase_deg,"
      "fitted_mag_m_per_n,fitted_phase_deg\n";
  PhaseUnwrapper pa, pt, pf;
  for (const BodePoint& p : m.bode) {
    put(&out, p.frequency_hz, ',');
    put(&out, std::abs(p.achieved), ',');
    put(&out, pa(p.achieved), ',');
    put(&out, std::abs(p.target), ',');
    put(&out, pt(p.target), ',');
    put(&out, std::abs(p.fitted), ',');
    put(&out, pf(p.fitted), '\n');
  }
  return out;
}

nlohmann::ordered_json measurementRecord(const ImpedanceMeasurement& m,
                                         const std::string& csv_name) {
  nlohmann::ordered_json j;
  j["scenario"] = orderedScenarioJson(m.scenario);
  const bool x_axis = m.probe.direction(0) != 0.0;
  nlohmann::ordered_json probe;
  probe["kind"] = probeName(m.probe.kind);
  probe["axis"] = x_axis ? "x" : "y";
  probe["amplitude_n"] = m.probe.amplitude;
  probe["start_s"] = m.probe.start;
  if (m.probe.kind == ProbeKind::kChirp) {
    probe["sweep"] = "exponential";
    probe["duration_s"] = m.probe.duration;
    probe["f0_hz"] = m.probe.f0;
    probe["f1_hz"] = m.probe.f1;
  }
  probe["record_s"] = m.record;
  j["probe"] = probe;
  j["target"] = {{"m", m.target_m}, {"d", m.target_d}, {"k", m.target_k}};
  nlohmann::ordered_json fit;
  fit["axis"] = x_axis ? "x" : "y";
  fit["m"] = m.fit.m;
  fit["d"] = m.fit.d;
  fit["k"] = m.fit.k;
  fit["r2"] = m.fit.r2;
  fit["samples"] = m.fit.samples;
  fit["out_of_reach_s"] = m.out_of_reach_s;  // > 0: see "warning"
  j["fit"] = fit;
  if (const std::string w = measurementWarning(m); !w.empty()) j["warning"] = w;
  j["bode"] = {{"csv", csv_name}, {"achieved", "DFT of the simulated record"}};
  return j;
}

void writeMeasurement(const std::string& csv_path, const ImpedanceMeasurement& m) {
  const std::string name = std::filesystem::path(csv_path).filename().string();
  // The one rule of run_log.h: a record beside a regular file only, never beside a FIFO or device.
  if (const std::string record = recordPathBeside(csv_path); !record.empty())
    writeFileAtomically(record, measurementRecord(m, name).dump(2) + "\n");
  writeFileAtomically(csv_path, bodeCsv(m));
}

}  // namespace implab
