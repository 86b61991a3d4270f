#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "implab/impedance_measurement.h"

namespace implab {

void ImpedanceFitter::add(double force, double x, double v, double a) {
  const double phi[3] = {a, v, x};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) ata_[i][j] += phi[i] * phi[j];
    atb_[i] += phi[i] * force;
  }
  sum_ff_ += force * force;
  ++n_;
}

ImpedanceFit ImpedanceFitter::fit() const {
  // The columns differ by orders of magnitude (ẍ ~ ω² x): solve the normal equations scaled to a
  // unit diagonal, by a rank-revealing factorisation.
  Eigen::Matrix3d A;
  Eigen::Vector3d b, scale;
  for (int i = 0; i < 3; ++i) {
    scale(i) = ata_[i][i] > 0.0 ? 1.0 / std::sqrt(ata_[i][i]) : 0.0;
    if (scale(i) == 0.0)
      throw std::runtime_error("impedance fit: the response has no motion to fit (a, v or x is 0)");
  }
  for (int i = 0; i < 3; ++i) {
    b(i) = atb_[i] * scale(i);
    for (int j = 0; j < 3; ++j) A(i, j) = ata_[i][j] * scale(i) * scale(j);
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  if (lu.rank() < 3)
    throw std::runtime_error(
        "impedance fit: the probe does not excite mass, damping and stiffness");
  const Eigen::Vector3d y = lu.solve(b);
  const Eigen::Vector3d theta = y.cwiseProduct(scale);
  ImpedanceFit f;
  f.m = theta(0);
  f.d = theta(1);
  f.k = theta(2);
  f.samples = n_;
  // Σ(F − φᵀθ)² = ΣF² − 2 θᵀΣφF + θᵀ(ΣφφᵀYθ), in the scaled variables.
  const double ss_res = std::max(0.0, sum_ff_ - 2.0 * y.dot(b) + y.dot(A * y));
  f.r2 = sum_ff_ > 0.0 ? 1.0 - ss_res / sum_ff_ : 0.0;
  return f;
}

std::complex<double> massSpringDamperAdmittance(double m, double d, double k, double f_hz) {
  const std::complex<double> s(0.0, 2.0 * M_PI * f_hz);
  return 1.0 / (m * s * s + d * s + k);
}

std::vector<double> logFrequencies(double f0, double f1, int n) {
  std::vector<double> f;
  for (int i = 0; i < n; ++i)
    f.push_back(n == 1 ? f0 : f0 * std::pow(f1 / f0, double(i) / double(n - 1)));
  return f;
}

FrequencyResponse::FrequencyResponse(std::vector<double> frequencies_hz, double t0, double h)
    : freq_(std::move(frequencies_hz)), t0_(t0), h_(h) {
  const size_t n = freq_.size();
  phasor_.resize(n);
  step_.resize(n);
  sum_x_.assign(n, {});
  sum_f_.assign(n, {});
  for (size_t i = 0; i < n; ++i) {
    const double w = 2.0 * M_PI * freq_[i];
    phasor_[i] = std::polar(1.0, -w * t0_);
    step_[i] = std::polar(1.0, -w * h_);
  }
}

void FrequencyResponse::add(double dforce, double dx) {
  constexpr long kResync = 4096;  // re-anchor the rotating phasors against round-off drift
  const bool resync = (n_ + 1) % kResync == 0;
  for (size_t i = 0; i < freq_.size(); ++i) {
    sum_x_[i] += dx * phasor_[i];
    sum_f_[i] += dforce * phasor_[i];
    if (resync)
      phasor_[i] = std::polar(1.0, -2.0 * M_PI * freq_[i] * (t0_ + double(n_ + 1) * h_));
    else
      phasor_[i] *= step_[i];
  }
  ++n_;
}

std::vector<std::complex<double>> FrequencyResponse::response() const {
  std::vector<std::complex<double>> h(freq_.size());
  for (size_t i = 0; i < freq_.size(); ++i) h[i] = sum_x_[i] / sum_f_[i];
  return h;
}

}  // namespace implab
