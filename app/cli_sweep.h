// `impedance-lab-cli sweep` and `merge`: many runs of a scenario reduced to their metrics, one CSV
// row per run (core/include/implab/sweep.h does the work; this is the command line around it).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli.h"

namespace implab::cli {

struct SweepArgs : ScenarioArgs {
  std::vector<std::string> grids;
  std::optional<long> random;
  std::optional<std::string> seed;
  std::optional<int> jobs;
  std::string shard;
  bool quiet = false;
  std::string out;
  std::string plot, map;  // --plot FILE.png|FILE.svg --map METRIC
};

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
};

CLI::App* addSweepCommand(CLI::App& app, SweepArgs* a);
CLI::App* addMergeCommand(CLI::App& app, MergeArgs* a);
int sweepCommand(const SweepArgs& a);
int mergeCommand(const MergeArgs& a);

}  // namespace implab::cli
