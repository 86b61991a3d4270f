#pragma once

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "implab/atomic_file.h"
#include "implab/scenario.h"

namespace implab::cli {

// Exit codes: 0 ran, 2 bad input (nothing written), 3 the simulation diverged, 4 an output file
// could not be written (disk full, ...; no partial file is left), 5 `run --compare` found an error
// against the reference above --tolerance-m (positions) or --tolerance-n (forces).
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitWriteFailed = 4;
constexpr int kExitToleranceExceeded = 5;

// The scenario options the commands share: --scenario NAME|FILE, each --set KEY=VALUE in order,
// --plant, and (run and sweep) --duration and --step.
struct ScenarioArgs {
  std::string scenario = "paper";
  std::vector<std::string> sets;
  std::string plant;
  std::optional<double> duration, step;
};

// `loaded` (the scenario the name or file gave) with those options applied in that order, and
// validated; throws ScenarioError naming the option.
Scenario commandLineScenario(const ScenarioArgs& a, Scenario loaded);
// Whether every output's place can be written (resolveOutputTarget), checked before any run so
// that a failure writes nothing: false after printing why. Empty paths and "-" (standard output)
// are skipped.
bool outputPlacesWritable(std::initializer_list<std::string> paths);
// Whether no output is an input or another output (refuseSameFiles: however each is spelt):
// false after printing why. Checked before anything is opened; exit 2.
bool outputsApart(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);
// The check of an option that takes a whole number from lo to hi: "--random 1.5" is refused as
// "--random: 1.5 is not a whole number: allowed 1 to 2^40" (range_text), where CLI11 alone said
// only "Could not convert". A number in range passes on to the option's own conversion.
CLI::Validator wholeNumberIn(long lo, long hi, const std::string& range_text);
// The check of an option that takes a path (--csv, --json, --plot, --compare, --video, --out): an
// empty one ("--csv ''", as an unset shell variable gives) is refused with exit 2 as
// "--csv: the path is empty (a file, or - for stdout)", `expected` in the brackets, where it was
// taken for the option left out (nothing written) or, by measure, for a file to write (exit 4).
CLI::Validator pathGiven(const std::string& expected);
// The file a --scenario argument names, or "" for a built-in name.
std::string scenarioFileOf(const std::string& name_or_path);

int main(int argc, char** argv);

}  // namespace implab::cli
