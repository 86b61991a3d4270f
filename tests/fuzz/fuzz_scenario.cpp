// libFuzzer: arbitrary bytes as a scenario file. Accepted scenarios are simulated for 0.05 s; any
// crash, sanitizer report, uncaught exception or non-finite output without the diverged status
// is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "implab/run.h"
#include "implab/scenario_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  implab::Scenario sc;
  try {
    sc = implab::parseScenario(text, "fuzz");
  } catch (const implab::ScenarioError&) {
    return 0;  // refused with a message: fine
  }
  // Bound the work of one input: 0.05 s of simulation, and not more than 50 000 steps.
  sc.sim.duration = 0.05;
  if (sc.sim.duration / sc.sim.step > 50000) sc.sim.step = sc.sim.duration / 50000;
  try {
    implab::validate(sc);
  } catch (const implab::ScenarioError&) {
    return 0;
  }
  implab::Simulator sim(sc);
  implab::RunOptions opts;
  opts.sample = sc.sim.step;
  opts.on_row = [](const implab::Snapshot& s) {
    if (!s.joints.q.allFinite() || !s.f.allFinite() || !s.u.allFinite()) std::abort();
  };
  implab::runToEnd(sim, opts);
  return 0;
}
