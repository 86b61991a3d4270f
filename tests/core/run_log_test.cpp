#include "implab/run_log.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "implab/csv_text.h"
#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab {
namespace {

// The decimal text of k/10^d, built from integers: the fixed notation a reader of the time column
// expects, independent of how the writer formats doubles.
std::string decimalText(long k, int d) {
  long scale = 1;
  for (int i = 0; i < d; ++i) scale *= 10;
  std::string frac = std::to_string(k % scale);
  while (frac.size() < static_cast<std::size_t>(d)) frac = "0" + frac;
  while (!frac.empty() && frac.back() == '0') frac.pop_back();
  std::string text = std::to_string(k / scale);
  if (!frac.empty()) text.append(".").append(frac);
  return text;
}

TEST(RunLog, TheTimeColumnIsFixedDecimalText) {
  EXPECT_EQ(decimalText(1, 4), "0.0001");
  EXPECT_EQ(decimalText(50100, 4), "5.01");
  Simulator sim(builtinScenario("paper"));
  for (long k = 0; k <= 60000; ++k) {
    if (k % 997 == 0 || k < 20 || k == 50100) {
      std::string row;
      appendCsvRow(&row, sim.snapshot());
      const std::string t = row.substr(0, row.find(','));
      EXPECT_EQ(t, decimalText(k, 4)) << "step " << k;
      EXPECT_EQ(std::strtod(t.c_str(), nullptr), sim.snapshot().t) << t;  // reads back exactly
    }
    sim.step();
  }
}

TEST(RunLog, TimesFarFromTheStepsScaleKeepTheirShortestText) {
  std::string s;
  appendTime(&s, 0.0);
  s += ' ';
  appendTime(&s, -1.0);  // nonpassive_t's "never"
  s += ' ';
  appendTime(&s, 3600.0001);
  s += ' ';
  appendTime(&s, 1e-9);
  s += ' ';
  appendTime(&s, 1e20);
  EXPECT_EQ(s, "0 -1 3600.0001 1e-09 1e+20");
}

}  // namespace
}  // namespace implab
