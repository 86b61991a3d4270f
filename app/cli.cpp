#include "cli.h"

#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_sweep.h"
#include "implab/atomic_file.h"
#include "implab/csv_text.h"
#include "implab/event.h"
#ifdef IMPLAB_WITH_UI
#include <QApplication>

#include "bode_figure.h"
#include "figure.h"
#include "video_recorder.h"
#endif
#include "implab/ffmpeg_encoder.h"
#include "implab/impedance_measurement.h"
#include "implab/reference_comparison.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/video.h"
#include "implab_version.h"

namespace implab::cli {

namespace {

struct RunArgs : ScenarioArgs {
  std::string impedance, wall;  // --impedance on|off, --wall on|off
  double sample = 1e-3;         // --sample, or a replayed record's sample_s when not given
  bool sample_given = false;    // --sample was on the command line
  std::string csv;
  std::string json;
  std::string plot;
  std::string compare;                 // reference CSV
  std::optional<double> tol_m, tol_n;  // [m], [N]
  std::string video, size = "1280x720", layout = "scene+plots";
  int fps = 50;
  bool quiet = false;
};

struct MeasureArgs : ScenarioArgs {  // no --duration or --step: the probe sets them
  std::string axis = "x";
  std::string probe = "chirp";
  MeasureOptions opts;
  std::string out, plot;
  bool quiet = false;
};

bool figurePathOk(const std::string& path) {
  const auto ext = std::filesystem::path(path).extension();
  return ext == ".png" || ext == ".svg";
}

// --plot FILE of run and measure: a PNG or SVG name, in a build that can draw.
void checkPlotPath(const std::string& path) {
  if (!figurePathOk(path))
    throw ScenarioError("plot", "--plot = '" + path + "' must end in .png or .svg");
#ifndef IMPLAB_WITH_UI
  throw ScenarioError("plot", "--plot needs the Qt build (this one was built without Qt)");
#endif
}

// Whether rows every `sample` seconds fall on steps of `step` (sampleStride's test).
bool fitsStep(double sample, double step) {
  try {
    sampleStride(sample, step);
    return true;
  } catch (const ScenarioError&) {
    return false;
  }
}

// --scenario, then every --set in order, then the shorthand flags, which win; the scenario's (or
// record's) events are validated against the result.
// A replayed record's sample_s is the CSV's row interval unless --sample says otherwise, so that
// the record reproduces its CSV.
Experiment buildExperiment(RunArgs& a) {
  const ExperimentSource src = loadExperimentSource(a.scenario);
  Scenario sc = commandLineScenario(a, src.scenario);
  if (!a.impedance.empty()) setParameter(sc, "impedance.enabled", a.impedance);
  if (!a.wall.empty()) setParameter(sc, "wall.enabled", a.wall);
  validate(sc);
  if (!a.sample_given && src.sample_s) {
    // Named as the record's, not as a --sample the user never gave (a --step can make it misfit).
    if (!fitsStep(*src.sample_s, sc.sim.step))
      throw ScenarioError(
          "sample", a.scenario + ": the record's run.sample_s = " + numberText(*src.sample_s) +
                        " s is not a positive whole multiple of sim.step = " +
                        numberText(sc.sim.step) + " s; give --sample S");
    a.sample = *src.sample_s;
  } else if (!a.sample_given && !fitsStep(a.sample, sc.sim.step)) {
    // The default 1 ms does not fit a --step such as 3e-4 s: the first multiple of the step above
    // it (1.2 ms), rather than a refusal of an option the user never gave.
    a.sample = std::ceil(a.sample / sc.sim.step) * sc.sim.step;
  }
  // A record's events count steps of its own sim.step, whatever --step the replay takes.
  try {
    return {sc, eventsFromJson(src.events, sc, src.scenario.sim.step)};
  } catch (const ScenarioError& e) {  // named by its file, as the file's other errors are
    throw ScenarioError(e.field(), a.scenario + ": " + e.what());
  }
}

// --video, --fps, --size, --layout: checked before anything runs, ffmpeg found on PATH.
VideoSettings videoSettings(const RunArgs& a, const Scenario& sc, std::string* ffmpeg) {
  VideoSettings v;
  v.path = a.video;
  v.format = videoFormatForPath(a.video);
  parseVideoSize(a.size, &v.width, &v.height);
  v.layout = parseVideoLayout(a.layout);
  v.fps = a.fps;
  validate(v, sc.sim.step, frameRange(0.0, sc.sim.duration, v.fps, sc.sim.step).count);
#ifndef IMPLAB_WITH_UI
  throw ScenarioError("video", "--video needs the Qt build (this one was built without Qt)");
#endif
  const std::string missing = ffmpegMissingReason();
  if (!missing.empty()) throw ScenarioError("video", missing);
  *ffmpeg = *findOnPath("ffmpeg");
  return v;
}

void printSummary(const Scenario& sc, const RunResult& r, double wall_s) {
  // After a reset the run's clock starts over: the steps are all of them, t is since the reset.
  const std::string since =
      r.resets == 0 ? "" : " since the last of " + std::to_string(r.resets) + " reset(s)";
  std::fprintf(stderr, "%s on the %s plant: %ld steps of %g s, t = 0 to %.6g s%s%s\n",
               sc.name.c_str(), plantDescription(sc).c_str(), r.steps, sc.sim.step, r.t_end,
               since.c_str(), r.diverged ? " (DIVERGED)" : "");
  for (const auto& c : metricColumns()) {
    const double v = *metricValue(r.metrics, c.name);
    if (std::isnan(v))
      std::fprintf(stderr, "  %-22s none\n", c.name);
    else
      std::fprintf(stderr, "  %-22s %.6g %s\n", c.name, v, c.unit);
  }
  std::fprintf(stderr, "  wall clock             %.3f s (real-time factor %.1fx)\n", wall_s,
               wall_s > 0 ? double(r.steps) * sc.sim.step / wall_s : 0.0);
  if (r.diverged) std::fprintf(stderr, "%s\n", r.message.c_str());
}

// The comparison's figures, one line per column; true when a tolerance is exceeded.
bool printComparison(const ReferenceComparison& c, const RunArgs& a, std::FILE* to) {
  bool exceeded = false;
  std::fprintf(to, "comparison with %s (run interpolated at the reference's times):\n",
               c.reference().source.c_str());
  std::fprintf(to, "  %-6s %8s %14s %14s %12s  %s\n", "column", "samples", "rms", "max", "at t [s]",
               "tolerance");
  for (const ColumnError& e : c.errors()) {
    const bool position = e.quantity == RefQuantity::kX || e.quantity == RefQuantity::kY;
    const std::optional<double>& tol = position ? a.tol_m : a.tol_n;
    const char* unit = refQuantityUnit(e.quantity);
    std::string verdict = "-";
    if (tol) {
      const bool over = e.max > *tol;
      exceeded = exceeded || over;
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s %g %s", over ? "EXCEEDED" : "ok, within", *tol, unit);
      verdict = buf;
    }
    std::fprintf(to, "  %-6s %8ld %12.6g %s %12.6g %s %12.6g  %s\n", refQuantityName(e.quantity),
                 e.samples, e.rms, unit, e.max, unit, e.t_max, verdict.c_str());
  }
  return exceeded;
}

nlohmann::ordered_json comparisonJson(const ReferenceComparison& c, const RunArgs& a) {
  nlohmann::ordered_json j;
  j["reference"] = c.reference().source;  // as given (--compare ../out.csv), as the summary says
  for (const ColumnError& e : c.errors()) {
    nlohmann::ordered_json col;
    col["samples"] = e.samples;
    col["rms"] = e.rms;
    col["max"] = e.max;
    col["t_max_s"] = e.t_max;
    j["columns"][refQuantityName(e.quantity)] = col;
  }
  if (a.tol_m) j["tolerance_m"] = *a.tol_m;
  if (a.tol_n) j["tolerance_n"] = *a.tol_n;
  return j;
}

int runCommand(RunArgs a) {
  Scenario sc;
  Experiment exp;
  std::unique_ptr<Simulator> sim;
  std::optional<ReferenceComparison> comparison;
  VideoSettings video;
  std::string ffmpeg;
  try {
    exp = buildExperiment(a);
    sc = exp.scenario;
    sampleStride(a.sample, sc.sim.step);  // refuses a --sample that is not a multiple of the step
    if (!a.plot.empty()) checkPlotPath(a.plot);
    for (const auto& [name, tol] :
         {std::pair{"--tolerance-m", a.tol_m}, {"--tolerance-n", a.tol_n}}) {
      if (!tol) continue;
      if (a.compare.empty())
        throw ScenarioError("compare", std::string(name) + " needs --compare REF.csv");
      if (!std::isfinite(*tol) || *tol < 0.0)
        throw ScenarioError("compare", std::string(name) + " = " + numberText(*tol) +
                                           " must be a finite number >= 0");
    }
    if (!a.compare.empty()) {
      ReferenceCurve ref = loadReferenceCsv(a.compare);
      checkOverlap(ref, 0.0, double(stepCount(sc.sim.duration, sc.sim.step)) * sc.sim.step);
      comparison.emplace(std::move(ref));
    }
    if (!a.video.empty()) video = videoSettings(a, sc, &ffmpeg);
    sim = std::make_unique<Simulator>(sc);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }

  // The record goes beside a CSV that is a file, never beside a device or a FIFO (a path that
  // cannot be written at all is refused below, when it is opened).
  std::string record_path = a.json;  // where the JSON record goes; empty: nowhere
  if (record_path.empty()) record_path = recordPathBeside(a.csv);
  // No output may be an input or another output, however it is spelt.
  if (!outputsApart({{scenarioFileOf(a.scenario), "--scenario"}, {a.compare, "--compare"}},
                    {{a.csv, "--csv"},
                     {record_path, a.json.empty() ? "the record beside --csv" : "--json",
                      a.json.empty() ? "give the record another file with --json FILE" : ""},
                     {a.plot, "--plot"},
                     {a.video, "--video"}}))
    return kExitBadInput;
  if (a.csv == "-" && a.json == "-") {
    std::fprintf(stderr,
                 "impedance-lab-cli: --csv and --json cannot both be - (standard output): give "
                 "one of them a file\n");
    return kExitBadInput;
  }

  // Every output is opened or checked before the run, so a path that cannot be written (a
  // directory, a missing folder) stops here, with nothing created.
  std::unique_ptr<OutputStream> csv_out;  // the rows: a file, or - for standard output
  const bool to_stdout = a.csv == "-";
  try {
    if (!a.csv.empty()) csv_out = std::make_unique<OutputStream>(a.csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  if (!outputPlacesWritable({record_path, a.plot})) return kExitWriteFailed;

#ifdef IMPLAB_WITH_UI
  // The QApplication before the recorder's widgets, and gone after them.
  std::unique_ptr<QApplication> qapp;
  if (!a.plot.empty() || !a.video.empty()) qapp = ui::headlessApplication();
  std::unique_ptr<ui::VideoRecorder> recorder;
  if (!a.video.empty()) {
    try {
      recorder = std::make_unique<ui::VideoRecorder>(video, sc, 0.0, sc.sim.duration, ffmpeg);
    } catch (const std::exception& e) {  // a refused target (a folder, no folder), no ffmpeg
      std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
      return kExitWriteFailed;
    }
  }
#endif

  std::string buf;  // one row at a time; the stream buffers
  const bool write_rows = csv_out != nullptr;
  std::vector<Snapshot> plot_rows;
  if (write_rows) csv_out->write(csvHeader());

  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  RunOptions opts;
  opts.sample = a.sample;
  opts.events = &exp.events;
  if (write_rows || !a.plot.empty()) {
    opts.on_row = [&](const Snapshot& s) {
      if (!a.plot.empty()) plot_rows.push_back(s);
      if (!write_rows) return;
      appendCsvRow(&buf, s);
      csv_out->write(buf);
      buf.clear();
    };
  }
#ifdef IMPLAB_WITH_UI
#endif
  // Every step: the reference comparison and the video's frames, each when asked for.
  if (comparison || !a.video.empty())
    opts.on_step = [&](const Snapshot& s) {
      if (comparison) comparison->add(s);
#ifdef IMPLAB_WITH_UI
      if (recorder) recorder->add(s, *sim);
#endif
      return true;
    };
  if (show_progress)
    opts.on_progress = [](double f) { std::fprintf(stderr, "\r  running %3.0f%%", 100.0 * f); };

  const auto t0 = std::chrono::steady_clock::now();
  RunResult r;
  try {
    r = runToEnd(*sim, opts);
    if (show_progress) std::fprintf(stderr, "\r               \r");
#ifdef IMPLAB_WITH_UI
    if (recorder) recorder->finish();  // before the CSV: a failed video leaves no files at all
#endif
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!record_path.empty()) {
      const std::string csv_name = a.csv.empty() ? ""
                                   : to_stdout   ? "-"
                                                 : std::filesystem::path(a.csv).filename().string();
      nlohmann::ordered_json record = runRecord(sc, r.diverged, r.message, r.steps, r.resets,
                                                r.t_end, a.sample, csv_name, r.metrics);
      record["run"]["wall_clock_s"] = wall_s;
      record["run"]["real_time_factor"] = wall_s > 0 ? double(r.steps) * sc.sim.step / wall_s : 0.0;
      record["events"] = eventsToJson(exp.events);  // with the scenario at t = 0: the experiment
      if (comparison) record["compare"] = comparisonJson(*comparison, a);
      const std::string text = record.dump(2) + "\n";
      // The record first: a CSV never stands without the parameters that made it.
      if (record_path == "-")
        std::fwrite(text.data(), 1, text.size(), stdout);
      else
        writeFileAtomically(record_path, text);
    }
    if (csv_out) csv_out->commit();
#ifdef IMPLAB_WITH_UI
    if (!a.plot.empty()) ui::writeRunFigure(QString::fromStdString(a.plot), sc, plot_rows);
#endif
    if (!a.quiet)
      printSummary(sc, r, wall_s);
    else if (r.diverged)  // -q: the error alone
      std::fprintf(stderr, "impedance-lab-cli: %s\n", r.message.c_str());
#ifdef IMPLAB_WITH_UI
    if (recorder && !a.quiet)
      std::fprintf(stderr,
                   "  video              %s: %ld frames of %dx%d at %d fps (%s, %s), drawn at "
                   "%.1f frames/s, %.1f frames/s with the run and the encoding\n",
                   a.video.c_str(), recorder->frames(), video.width, video.height, video.fps,
                   videoFormatName(video.format), videoLayoutName(video.layout),
                   recorder->drawSeconds() > 0 ? recorder->frames() / recorder->drawSeconds() : 0.0,
                   wall_s > 0 ? recorder->frames() / wall_s : 0.0);
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  if (r.diverged) return kExitDiverged;
  if (comparison && printComparison(*comparison, a, to_stdout ? stderr : stdout))
    return kExitToleranceExceeded;
  return kExitOk;
}

int measureCommand(MeasureArgs a) {
  Scenario sc;
  try {
    // A measurement takes a file's scenario, not its events; it says so (even with -q).
    const ExperimentSource src = loadExperimentSource(a.scenario);
    if (src.events.is_array() && !src.events.empty())
      std::fprintf(stderr,
                   "impedance-lab-cli: warning: measure probes the scenario of '%s' as it "
                   "starts; its %zu event(s) are not replayed\n",
                   a.scenario.c_str(), src.events.size());
    sc = commandLineScenario(a, src.scenario);
    a.opts.axis = a.axis == "y" ? 1 : 0;
    a.opts.probe = a.probe == "step" ? ProbeKind::kStep : ProbeKind::kChirp;
    if (!a.plot.empty()) checkPlotPath(a.plot);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }
  if (a.out == "-") {  // not standard output: the fit lives in the record beside the CSV
    std::fprintf(stderr,
                 "impedance-lab-cli: --out = '-' is not supported by measure: it writes the Bode "
                 "data to FILE.csv and the fit beside it to FILE.json; give --out a file name\n");
    return kExitBadInput;
  }
  const std::string record_path = recordPathBeside(a.out);  // "" beside a FIFO or a device
  if (!outputsApart({{scenarioFileOf(a.scenario), "--scenario"}},
                    {{a.out, "--out"},
                     {record_path, "the record beside --out", "give --out another name"},
                     {a.plot, "--plot"}}))
    return kExitBadInput;
  if (!outputPlacesWritable({a.out, record_path, a.plot})) return kExitWriteFailed;
  if (!a.quiet && ::isatty(STDERR_FILENO))
    a.opts.on_progress = [](double f) { std::fprintf(stderr, "\r  measuring %3.0f%%", 100.0 * f); };
  ImpedanceMeasurement m;
  try {
    m = measureImpedance(sc, a.opts);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::runtime_error& e) {  // the fit is undetermined: nothing to write
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitBadInput;
  }
  if (a.opts.on_progress) std::fprintf(stderr, "\r                 \r");
  if (m.diverged) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", m.message.c_str());
    return kExitDiverged;
  }
  try {
    writeMeasurement(a.out, m);  // the record first, then the CSV (as the GUI's Export)
#ifdef IMPLAB_WITH_UI
    if (!a.plot.empty()) {
      auto qapp = ui::headlessApplication();
      ui::writeBodeFigure(QString::fromStdString(a.plot), m);
    }
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
  }
  if (!a.quiet) {
    const char* ax = a.opts.axis == 0 ? "x" : "y";
    std::printf("impedance along %s (%s probe, %g N; %ld samples):\n", ax, a.probe.c_str(),
                a.opts.amplitude, m.fit.samples);
    std::printf("  %-10s %12s %12s %9s\n", "", "fitted", "target", "deviation");
    auto line = [](const char* what, double fit, double target, const char* unit) {
      std::printf("  %-10s %12.6g %12.6g %+8.2f %%  %s\n", what, fit, target,
                  100.0 * (fit - target) / target, unit);
    };
    line("mass", m.fit.m, m.target_m, "kg");
    line("damping", m.fit.d, m.target_d, "N*s/m");
    line("stiffness", m.fit.k, m.target_k, "N/m");
    std::printf("  r2 = %.6f\n", m.fit.r2);
  }
  // Even with -q, as an error would be: the fit above does not describe the impedance.
  if (const std::string w = measurementWarning(m); !w.empty())
    std::fprintf(stderr, "impedance-lab-cli: warning: %s\n", w.c_str());
  return kExitOk;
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
    resolveOutputTarget(out);  // a directory or a missing folder: refused before the two runs
    auto qapp = ui::headlessApplication();
    ui::writePaperFigure(QString::fromStdString(out));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return kExitWriteFailed;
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

// Ctrl+C, a kill or a closed terminal during a long run: the outputs' temporaries go, the user's
// files stay as they were, and the process then ends by the same signal (its exit status says so).
extern "C" void onTerminatingSignal(int sig) {
  removePendingTemporaries();
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void removeTemporariesOnSignals() {
  // A file-size limit (ulimit -f, RLIMIT_FSIZE) kills a writer by SIGXFSZ, which left its
  // temporary behind; ignored, the write fails with EFBIG, as on a full disk, and the output's
  // own failure path removes the temporary, keeps the older file and exits 4 naming it.
  ::signal(SIGXFSZ, SIG_IGN);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;  // nohup
    struct sigaction sa {};
    sa.sa_handler = onTerminatingSignal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

// An empty value of a numeric option ("--duration ''") is refused as "abc" is: CLI11 converts ""
// to a default value, so that an empty --duration or --tolerance-m was no option and an empty
// --sample was 0. Every option whose type is a number, of every subcommand, once the app is
// built; as a transform, so that it runs before the option's own checks (--fps, --tail).
void refuseEmptyNumbers(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const std::string base = type.substr(0, type.find(':'));  // "INT:..." with a validator's text
    if (base != "FLOAT" && base != "INT" && base != "UINT") continue;
    CLI::Validator empty(
        [](std::string& text) -> std::string {
          return text.empty() ? "an empty value is not a number" : std::string();
        },
        "");
    opt->transform(empty.non_modifying());
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    refuseEmptyNumbers(*sub);
}

}  // namespace

std::string scenarioFileOf(const std::string& name_or_path) {
  return isScenarioName(name_or_path) ? std::string() : name_or_path;
}

bool outputsApart(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
  try {
    refuseSameFiles(inputs, outputs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return false;
  }
  return true;
}

CLI::Validator wholeNumberIn(long lo, long hi, const std::string& range_text) {
  return CLI::Validator(
      [lo, hi, range_text](std::string& text) -> std::string {
        long v = 0;
        const char* end = text.data() + text.size();
        const char* begin = text.data() + (!text.empty() && text[0] == '+');  // +5 is 5
        const auto r = std::from_chars(begin, end, v);
        if (r.ec == std::errc() && r.ptr == end && v >= lo && v <= hi) return {};
        const bool digits = r.ec != std::errc::invalid_argument && r.ptr == end;
        // 1e10 is whole too: out of range, or to be written in digits.
        char* stop = nullptr;
        const double d = std::strtod(text.c_str(), &stop);
        const bool whole = digits || (stop != text.c_str() && *stop == '\0' && std::isfinite(d) &&
                                      d == std::floor(d));
        if (whole && !digits && d >= double(lo) && d <= double(hi))
          return text + " must be written in digits: allowed " + range_text;
        return text + (whole ? " is out of range" : " is not a whole number") + ": allowed " +
               range_text;
      },
      "");
}

CLI::Validator pathGiven(const std::string& expected) {
  return CLI::Validator(
      [expected](std::string& text) -> std::string {
        return text.empty() ? "the path is empty (" + expected + ")" : std::string();
      },
      "");
}

bool outputPlacesWritable(std::initializer_list<std::string> paths) {
  try {
    for (const std::string& p : paths)
      if (!p.empty() && p != "-") resolveOutputTarget(p);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "impedance-lab-cli: %s\n", e.what());
    return false;
  }
  return true;
}

Scenario commandLineScenario(const ScenarioArgs& a, Scenario sc) {
  for (const auto& s : a.sets) applyOverride(sc, s);
  if (!a.plant.empty()) setParameter(sc, "sim.plant", a.plant);
  if (a.duration) setParameter(sc, "sim.duration", *a.duration);
  if (a.step) setParameter(sc, "sim.step", *a.step);
  validate(sc);
  return sc;
}

int main(int argc, char** argv) {
  removeTemporariesOnSignals();
  CLI::App app{
      "Impedance Lab, headless: runs the paper's impedance-control experiment and others."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "impedance-lab-cli " IMPLAB_VERSION_LINE,
                       "Print the version and the commit it was built from, and exit");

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
  run->add_option("--sample", ra.sample,
                  "Row interval of the CSV [s], a multiple of the step (default 0.001, or the "
                  "first multiple of --step above it; a replayed record's own interval)");
  run->add_option("--csv", ra.csv,
                  "Write rows to FILE (its JSON record to FILE.json beside it when FILE is a "
                  "regular file), or - for stdout")
      ->check(pathGiven("a file, or - for stdout"));
  run->add_option("--json", ra.json,
                  "Write the run's JSON record (scenario and summary) to FILE instead, or - for "
                  "stdout")
      ->check(pathGiven("a file, or - for stdout"));
  run->add_option("--plot", ra.plot, "Draw X, Y and force of the run to FILE.png or FILE.svg")
      ->check(pathGiven("FILE.png or FILE.svg"));
  run->add_option("--compare", ra.compare,
                  "Compare the run with a reference CSV (columns t or time, and x, y, fx, fy)")
      ->check(pathGiven("a reference CSV file"));
  run->add_option("--tolerance-m", ra.tol_m,
                  "With --compare: exit 5 when a position's max error exceeds this [m]");
  run->add_option("--tolerance-n", ra.tol_n,
                  "With --compare: exit 5 when a force's max error exceeds this [N]");
  CLI::Option* video = run->add_option(
      "--video", ra.video,
      "Render the run to FILE.mp4 (H.264), FILE.webm (VP9) or FILE.gif, with ffmpeg");
  video->check(pathGiven("FILE.mp4, FILE.webm or FILE.gif"));
  run->add_option("--fps", ra.fps, "Video frame rate [frames/s]; must divide the step rate")
      ->check(wholeNumberIn(
          kMinVideoFps, kMaxVideoFps,
          std::to_string(kMinVideoFps) + " to " + std::to_string(kMaxVideoFps) + " frames/s"))
      ->capture_default_str()
      ->needs(video);
  run->add_option("--size", ra.size, "Video frame size WIDTHxHEIGHT [px]")
      ->capture_default_str()
      ->needs(video);
  run->add_option("--layout", ra.layout, "Video layout: scene or scene+plots")
      ->capture_default_str()
      ->needs(video);
  run->add_flag("--quiet,-q", ra.quiet, "No summary (errors are still printed)");

  MeasureArgs ma;
  CLI::App* measure = app.add_subcommand(
      "measure", "Measure the impedance the closed loop achieves in free space: fit and Bode data");
  measure->add_option("--scenario", ma.scenario, "Built-in scenario name or a scenario .json file")
      ->capture_default_str();
  measure->add_option("--set", ma.sets, "Override a parameter, KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  measure->add_option("--plant", ma.plant, "Plant: analytic or box2d")
      ->check(CLI::IsMember({"analytic", "box2d"}));
  measure->add_option("--axis", ma.axis, "Axis of the probe force")
      ->check(CLI::IsMember({"x", "y"}))
      ->capture_default_str();
  measure->add_option("--probe", ma.probe, "Probe: chirp (0.1 to 50 Hz) or step")
      ->check(CLI::IsMember({"chirp", "step"}))
      ->capture_default_str();
  measure->add_option("--amplitude", ma.opts.amplitude, "Probe force amplitude [N]")
      ->capture_default_str();
  measure->add_option("--sweep", ma.opts.duration, "Chirp sweep duration [s]")
      ->capture_default_str();
  measure->add_option("--f0", ma.opts.f0, "Chirp start frequency [Hz]")->capture_default_str();
  measure->add_option("--f1", ma.opts.f1, "Chirp end frequency [Hz]")->capture_default_str();
  // Without --tail the record's tail is automatic (a negative tail inside); a negative --tail
  // given is refused, not taken as that.
  measure
      ->add_option("--tail", ma.opts.tail,
                   "Record after the sweep or step [s], 0 to " +
                       std::to_string(int(kMaxMeasureTailS)) + "; default 8 decay times 2Mt/Dt")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0') return {};  // not a number: CLI11 says so
            if (v >= 0.0 && v <= kMaxMeasureTailS) return {};
            return text + " s is out of range: allowed 0 to " +
                   std::to_string(int(kMaxMeasureTailS)) +
                   " s (leave it out for 8 decay times 2Mt/Dt)";
          },
          ""));
  measure->add_option("--points", ma.opts.points, "Frequencies in the Bode data")
      ->check(wholeNumberIn(
          kMinMeasurePoints, kMaxMeasurePoints,
          std::to_string(kMinMeasurePoints) + " to " + std::to_string(kMaxMeasurePoints)))
      ->capture_default_str();
  measure->add_option("--out", ma.out, "Bode data FILE.csv (the fit and probe to FILE.json)")
      ->check(pathGiven("FILE.csv"))
      ->required();
  measure->add_option("--plot", ma.plot, "Draw the Bode plot to FILE.png or FILE.svg")
      ->check(pathGiven("FILE.png or FILE.svg"));
  measure->add_flag("--quiet,-q", ma.quiet, "Do not print the fit");

  std::string figure_name, figure_out;
  CLI::App* figure = app.add_subcommand("figure", "Draw a figure of the paper (PNG or SVG)");
  figure->add_option("name", figure_name, "Which figure: paper (with and without the filter)")
      ->required();
  figure->add_option("--out", figure_out, "Output FILE.png or FILE.svg")
      ->check(pathGiven("FILE.png or FILE.svg"))
      ->required();

  SweepArgs sa;
  CLI::App* sweep = addSweepCommand(app, &sa);
  MergeArgs mg;
  CLI::App* merge = addMergeCommand(app, &mg);

  CLI::App* list = app.add_subcommand(
      "list", "List the built-in scenarios and every key with its default, unit and range");
  refuseEmptyNumbers(app);

  // CLI11 takes an unknown word in the subcommand's place for a missing subcommand; name it.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->get_name() == word;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "impedance-lab-cli: unknown subcommand '%s': the subcommands are %s\n",
                   word.c_str(), names.c_str());
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  if (*run) {
    ra.sample_given = run->count("--sample") > 0;
    return runCommand(ra);
  }
  if (*measure) return measureCommand(ma);
  if (*list) return listCommand();
  if (*sweep) return sweepCommand(sa);
  if (*merge) return mergeCommand(mg);
  if (*figure) return figureCommand(figure_name, figure_out);
  return kExitBadInput;
}

}  // namespace implab::cli
