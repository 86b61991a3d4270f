#include "cli.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_sweep.h"
#include "implab/atomic_file.h"
#ifdef IMPLAB_WITH_UI
#include <QApplication>

#include "figure.h"
#endif
#include "implab/run.h"
#include "implab/scenario_io.h"

namespace implab::cli {

namespace {

struct RunArgs {
  std::string scenario = "paper";
  std::vector<std::string> sets;
  std::string impedance, wall, plant;
  std::optional<double> duration, step;
  double sample = 1e-3;
  std::string csv;
  std::string plot;
  bool quiet = false;
};

#ifdef IMPLAB_WITH_UI
// Charts need a QApplication; headless, on the offscreen platform unless one is chosen.
std::unique_ptr<QApplication> headlessApp() {
  static int argc = 1;
  static char name[] = "impedance-lab-cli";
  static char* argv[] = {name, nullptr};
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  return std::make_unique<QApplication>(argc, argv);
}
#endif

bool figurePathOk(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension();
  return ext == ".png" || ext == ".svg";
}

// --scenario, then every --set in order, then the shorthand flags, which win.
Scenario buildScenario(const RunArgs& a) {
  Scenario sc = loadScenario(a.scenario);
  for (const auto& s : a.sets) applyOverride(sc, s);
  if (!a.impedance.empty()) setParameter(sc, "impedance.enabled", a.impedance);
  if (!a.wall.empty()) setParameter(sc, "wall.enabled", a.wall);
  if (!a.plant.empty()) setParameter(sc, "sim.plant", a.plant);
  if (a.duration) setParameter(sc, "sim.duration", *a.duration);
  if (a.step) setParameter(sc, "sim.step", *a.step);
  validate(sc);
  return sc;
}

void printSummary(const Scenario& sc, const RunResult& r, double wall_s) {
  std::fprintf(stderr, "%s on the %s plant: %ld steps of %g s, t = 0 to %.6g s%s\n",
               sc.name.c_str(), plantDescription(sc).c_str(), r.steps, sc.sim.step, r.t_end,
               r.diverged ? " (DIVERGED)" : "");
  for (const auto& c : metricColumns()) {
    const double v = *metricValue(r.metrics, c.name);
    if (std::isnan(v))
      std::fprintf(stderr, "  %-22s none\n", c.name);
    else
      std::fprintf(stderr, "  %-22s %.6g %s\n", c.name, v, c.unit);
  }
  std::fprintf(stderr, "  wall clock             %.3f s (real-time factor %.1fx)\n", wall_s,
               wall_s > 0 ? r.t_end / wall_s : 0.0);
  if (r.diverged) std::fprintf(stderr, "%s\n", r.message.c_str());
}

int runCommand(const RunArgs& a) {
  Scenario sc;
  std::unique_ptr<Simulator> sim;
  try {
    sc = buildScenario(a);
    sampleStride(a.sample, sc.sim.step);  // refuses a --sample that is not a multiple of the step
    if (!a.plot.empty() && !figurePathOk(a.plot))
      throw ScenarioError("plot", "--plot = '" + a.plot + "' must end in .png or .svg");
#ifndef IMPLAB_WITH_UI
    if (!a.plot.empty())
      throw ScenarioError("plot", "--plot needs the Qt build (this one was built without Qt)");
#endif
    sim = std::make_unique<Simulator>(sc);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }

  std::unique_ptr<AtomicFile> csv_file;
  const bool to_stdout = a.csv == "-";
  try {
    if (!a.csv.empty() && !to_stdout) csv_file = std::make_unique<AtomicFile>(a.csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: --csv: %s\n", e.what());
    return kExitBadInput;
  }

  std::string buf;
  buf.reserve(1 << 17);
  auto flush = [&] {
    if (csv_file)
      csv_file->write(buf);
    else if (to_stdout)
      std::fwrite(buf.data(), 1, buf.size(), stdout);
    buf.clear();
  };
  const bool write_rows = csv_file || to_stdout;
  std::vector<Snapshot> plot_rows;
  if (write_rows) buf.append(csvHeader());

  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  RunOptions opts;
  opts.sample = a.sample;
  if (write_rows || !a.plot.empty()) {
    opts.on_row = [&](const Snapshot& s) {
      if (!a.plot.empty()) plot_rows.push_back(s);
      if (!write_rows) return;
      appendCsvRow(&buf, s);
      if (buf.size() > (1 << 16)) flush();
    };
  }
  if (show_progress)
    opts.on_progress = [](double f) { std::fprintf(stderr, "\r  running %3.0f%%", 100.0 * f); };

  const auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  try {
    r = runToEnd(*sim, opts);
    flush();
    if (show_progress) std::fprintf(stderr, "\r               \r");
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (csv_file) {
      nlohmann::ordered_json side =
          runRecord(sc, r.diverged, r.message, r.steps, r.t_end, a.sample,
                    std::filesystem::path(a.csv).filename().string(), r.metrics);
      side["run"]["wall_clock_s"] = wall_s;
      side["run"]["real_time_factor"] = wall_s > 0 ? r.t_end / wall_s : 0.0;
      // The sidecar first: a CSV never stands without the parameters that made it.
      writeFileAtomically(recordPathFor(a.csv), side.dump(2) + "\n");
      csv_file->commit();
    }
#ifdef IMPLAB_WITH_UI
    if (!a.plot.empty()) {
      auto qapp = headlessApp();
      ui::writeRunFigure(QString::fromStdString(a.plot), sc, plot_rows);
    }
#endif
    if (!a.quiet || r.diverged) printSummary(sc, r, wall_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  return r.diverged ? kExitDiverged : kExitOk;
}

int figureCommand(const std::string& which, const std::string& out) {
  if (which != "paper") {
    std::fprintf(stderr, "impedance-lab-cli: figure '%s' is unknown: the one figure is 'paper'\n",
                 which.c_str());
    return kExitBadInput;
  }
  if (!figurePathOk(out)) {
    std::fprintf(stderr, "impedance-lab-cli: --out = '%s' must end in .png or .svg\n", out.c_str());
    return kExitBadInput;
  }
#ifdef IMPLAB_WITH_UI
  try {
    auto qapp = headlessApp();
    ui::writePaperFigure(QString::fromStdString(out));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitOk;
#else
  std::fprintf(stderr,
               "impedance-lab-cli: figure needs the Qt build (this one was built without Qt)\n");
  return kExitBadInput;
#endif
}

int listCommand() {
  std::printf("Built-in scenarios (--scenario NAME):\n");
  for (const auto& b : builtinScenarios()) {
    const Scenario sc = builtinScenario(b.name);
    std::printf("  %-20s %s\n", b.name, sc.description.c_str());
  }
  std::printf("\nKeys (--set KEY=VALUE, or in a scenario file), with the paper's defaults:\n");
  std::printf("  %-22s %-14s %-8s %s\n", "key", "default", "unit", "allowed / meaning");
  const Scenario def;
  for (const auto& k : parameterKeys()) {
    std::string value = getParameter(def, k).dump();
    if (value.size() > 14) value = value.substr(0, 11) + "...";
    std::printf("  %-22s %-14s %-8s %s; %s\n", k.key, value.c_str(), *k.unit ? k.unit : "-",
                describeRange(k).c_str(), k.help);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Impedance Lab, headless: runs the paper's impedance-control experiment and others."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "impedance-lab-cli 0.1.0");

  RunArgs ra;
  CLI::App* run =
      app.add_subcommand("run", "Run a scenario at full speed; write CSV and a summary");
  run->add_option("--scenario", ra.scenario,
                  "Built-in scenario name (see `list`) or a scenario .json file")
      ->capture_default_str();
  run->add_option("--set", ra.sets,
                  "Override a parameter, KEY=VALUE (repeatable), e.g. impedance.kt=50")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  run->add_option("--impedance", ra.impedance, "Impedance filter on or off")
      ->check(CLI::IsMember({"on", "off"}));
  run->add_option("--wall", ra.wall, "Wall on or off")->check(CLI::IsMember({"on", "off"}));
  run->add_option("--plant", ra.plant, "Plant: analytic or box2d")
      ->check(CLI::IsMember({"analytic", "box2d"}));
  run->add_option("--duration", ra.duration, "Run length [s] (may outlast the trajectory)");
  run->add_option("--step", ra.step, "Fixed step h [s]");
  run->add_option("--sample", ra.sample, "Row interval of the CSV [s], a multiple of the step")
      ->capture_default_str();
  run->add_option("--csv", ra.csv,
                  "Write rows to FILE (parameters to FILE.json beside it), or - for stdout");
  run->add_option("--plot", ra.plot, "Draw X, Y and force of the run to FILE.png or FILE.svg");
  run->add_flag("--quiet,-q", ra.quiet, "No summary (errors are still printed)");

  std::string figure_name, figure_out;
  CLI::App* figure = app.add_subcommand("figure", "Draw a figure of the paper (PNG or SVG)");
  figure->add_option("name", figure_name, "Which figure: paper (with and without the filter)")
      ->required();
  figure->add_option("--out", figure_out, "Output FILE.png or FILE.svg")->required();

  SweepArgs sa;
  CLI::App* sweep = addSweepCommand(app, &sa);
  MergeArgs ma;
  CLI::App* merge = addMergeCommand(app, &ma);

  CLI::App* list = app.add_subcommand(
      "list", "List the built-in scenarios and every key with its default, unit and range");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (*run) return runCommand(ra);
  if (*list) return listCommand();
  if (*sweep) return sweepCommand(sa);
  if (*merge) return mergeCommand(ma);
  if (*figure) return figureCommand(figure_name, figure_out);
  return kExitBadInput;
}

}  // namespace implab::cli
