// Shared fixtures for the core tests: the paper's arm, reproducible random states, finite
// differences. Tolerances are named where they are used.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "implab/arm_model.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab::test {

inline ArmParams paperArm() { return ArmParams{}; }

// Deterministic pseudo-random values, so a failure reproduces.
class Random {
 public:
  explicit Random(unsigned seed = 12345) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(gen_); }
  Eigen::Vector2d vec(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi)}; }

 private:
  std::mt19937 gen_;
};

// Central difference of a vector or matrix function of one scalar.
template <class F>
auto centralDiff(F f, double x, double eps) {
  return ((f(x + eps) - f(x - eps)) / (2.0 * eps)).eval();
}

// All snapshots of a full run of a scenario, one every `sample` seconds.
inline std::vector<Snapshot> runRows(const Scenario& sc, double sample = 1e-3,
                                     RunResult* result = nullptr) {
  Simulator sim(sc);
  std::vector<Snapshot> rows;
  RunOptions opts;
  opts.sample = sample;
  opts.on_row = [&](const Snapshot& s) { rows.push_back(s); };
  const RunResult r = runToEnd(sim, opts);
  if (result) *result = r;
  return rows;
}

// The row nearest to time t (rows are evenly spaced from t = 0).
inline const Snapshot& rowAt(const std::vector<Snapshot>& rows, double t, double sample = 1e-3) {
  const auto i = static_cast<size_t>(std::llround(t / sample));
  return rows.at(std::min(i, rows.size() - 1));
}

}  // namespace implab::test
