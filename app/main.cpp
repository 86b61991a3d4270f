// impedance-lab: the interactive desktop simulator.
//   impedance-lab [--scenario NAME|FILE] [--paused] [--reference REF.csv]
//   impedance-lab --profile SECONDS --stats FILE.json    measure speed on the paper scenario
//   impedance-lab --screenshot FILE.png [--after SECONDS] a picture of the window, then quit
//   impedance-lab --version                              the release and the commit, then quit
#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFile>
#include <QIcon>
#include <QMessageBox>
#include <QTimer>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "implab/atomic_file.h"
#include "implab/event.h"
#include "implab/kept_runs.h"
#include "implab/scenario_io.h"
#include "implab_version.h"
#include "kept_runs.h"
#include "main_window.h"
#include "reference_panel.h"

namespace {

double rssMegabytes(const char* field) {  // VmHWM (peak) or VmRSS (now) from /proc
  QFile f("/proc/self/status");
  if (!f.open(QIODevice::ReadOnly)) return 0.0;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith(field))
      return line.mid(int(qstrlen(field))).trimmed().split(' ')[0].toDouble() / 1024.0;
  return 0.0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}

}  // namespace

int main(int argc, char** argv) {
  // Under a file-size limit (ulimit -f) a write past it fails with EFBIG, reported and cleaned up
  // like a full disk, instead of SIGXFSZ killing the program with an export's temporary left.
  std::signal(SIGXFSZ, SIG_IGN);
  // --version answers before QApplication exists, so it works without a display too.
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--version") == 0 || std::strcmp(argv[i], "-v") == 0) {
      std::printf("impedance-lab %s\n", IMPLAB_VERSION_LINE);
      return 0;
    }
  }
  QApplication app(argc, argv);
  QApplication::setApplicationName("impedance-lab");
  QApplication::setApplicationVersion(IMPLAB_VERSION_LINE);
  QApplication::setOrganizationName("ImpedanceLab");
  // The installed desktop entry and icon (cmake/packaging.cmake) share this id; the window's own
  // icon comes from the program's resources, so it shows from the build tree as well.
  QGuiApplication::setDesktopFileName("io.github.impedancelab.ImpedanceLab");
  QApplication::setWindowIcon(QIcon(":/icons/io.github.impedancelab.ImpedanceLab.svg"));
  QCommandLineParser cl;
  cl.setApplicationDescription("Impedance Lab: an interactive simulator of impedance control");
  cl.addHelpOption();
  cl.addVersionOption();  // handled above; listed in --help
  cl.addOption({"scenario", "Built-in scenario name or a scenario .json file.", "NAME|FILE"});
  cl.addOption({"paused", "Start paused."});
  cl.addOption({"dark", "Dark theme."});
  cl.addOption({"ghost", "Run the ghost (the same run without the filter) alongside."});
  cl.addOption({"reference",
                "A reference curve (CSV: t or time, and any of x, y, fx, fy) over the plots, with "
                "the run's error against it.",
                "REF.csv"});
  cl.addOption(
      {"profile", "Run the paper scenario for SECONDS, then write --stats and quit.", "SECONDS"});
  cl.addOption({"stats", "Where --profile writes its figures (JSON).", "FILE"});
  cl.addOption({"screenshot", "Save a picture of the window to FILE (PNG) and quit.", "FILE"});
  cl.addOption(
      {"after", "With --screenshot: simulated seconds to run first (default 6).", "SECONDS", "6"});
  cl.process(app);

  implab::ui::MainWindow::Options opts;
  const bool profiling = cl.isSet("profile"), shooting = cl.isSet("screenshot");
  opts.use_settings = !profiling && !shooting;
  if (profiling || shooting) opts.scenario = implab::builtinScenario("paper");
  std::vector<implab::Event> scheduled;   // a scenario file's events, run when reached
  std::vector<implab::KeptRunSpec> kept;  // and its kept runs, re-run
  if (cl.isSet("scenario")) {
    try {
      implab::ExperimentFile file = implab::loadExperimentFile(cl.value("scenario").toStdString());
      implab::Experiment& exp = file.experiment;
      kept = std::move(file.kept);
      opts.scenario = exp.scenario;
      if (!implab::isScenarioName(cl.value("scenario").toStdString()))
        opts.scenario_file = cl.value("scenario");  // a file: no export may replace it
      scheduled = std::move(exp.events);
    } catch (const implab::ScenarioError& e) {
      std::fprintf(stderr, "impedance-lab: %s\n", e.what());
      return 2;
    }
  }
  opts.start_paused = cl.isSet("paused");
  if (profiling && !cl.isSet("stats")) {
    std::fprintf(stderr, "impedance-lab: --profile needs --stats FILE.json\n");
    return 2;
  }

  implab::ui::MainWindow w(opts);
  if (!scheduled.empty()) w.loadScenario(*opts.scenario, nullptr, std::move(scheduled));
  for (const implab::KeptRunSpec& k : kept)
    w.keptRuns()->keep(k.experiment, QString::fromStdString(k.name));
  w.resize(1600, 1000);
  if (cl.isSet("dark")) w.setDark(true);
  if (cl.isSet("ghost")) w.setGhost(true);
  if (cl.isSet("reference")) {
    implab::ui::ReferencePanel* ref = w.referencePanel();
    if (!ref->load(cl.value("reference"))) {
      std::fprintf(stderr, "impedance-lab: %s\n", qPrintable(ref->refusal()));
      return 2;
    }
  }
  w.show();

  if (profiling) {
    bool ok = false;
    const double seconds = cl.value("profile").toDouble(&ok);
    if (!ok || seconds <= 0 || seconds > 86400) {
      std::fprintf(stderr,
                   "impedance-lab: --profile = %s must be a number of seconds in (0, 86400]\n",
                   qPrintable(cl.value("profile")));
      return 2;
    }
    const QString stats = cl.value("stats");
    const double rss_start = rssMegabytes("VmRSS:");
    // Measured over the profile window itself: sim time gained per wall second.
    static QElapsedTimer wall;
    static double sim_start = 0.0;
    static size_t frames_start = 0;
    QTimer::singleShot(0, &app, [&] {
      wall.start();
      sim_start = w.runner().status().t;
      frames_start = w.frameMilliseconds().size();
    });
    QTimer::singleShot(int(seconds * 1000), &app, [&] {
      const implab::RunnerStatus st = w.runner().status();
      const double elapsed = wall.nsecsElapsed() * 1e-9;
      const std::vector<double> frames(w.frameMilliseconds().begin() + long(frames_start),
                                       w.frameMilliseconds().end());
      nlohmann::ordered_json j;
      j["seconds"] = elapsed;
      j["sim_time_s"] = st.t - sim_start;
      j["rtf"] = (st.t - sim_start) / elapsed;
      j["fps"] = double(frames.size()) / elapsed;
      j["frames"] = frames.size();
      j["frame_ms_p50"] = percentile(frames, 0.50);
      j["frame_ms_p99"] = percentile(frames, 0.99);
      j["frame_ms_max"] = percentile(frames, 1.0);
      j["rss_start_mb"] = rss_start;
      j["rss_end_mb"] = rssMegabytes("VmRSS:");
      j["peak_rss_mb"] = rssMegabytes("VmHWM:");
      j["plant"] = st.plant;
      j["slow_motion"] = st.slow_motion;
      try {
        implab::writeFileAtomically(QFile::encodeName(stats).toStdString(), j.dump(2) + "\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "impedance-lab: %s\n", e.what());
        QApplication::exit(2);
        return;
      }
      std::printf("%s\n", j.dump(2).c_str());
      QApplication::quit();
    });
  }
  if (shooting) {
    const double after = std::clamp(cl.value("after").toDouble(), 0.0, 600.0);
    w.runner().setSpeed(10.0);  // get there quickly, then show it running at real time
    QTimer* poll = new QTimer(&w);
    QObject::connect(poll, &QTimer::timeout, &w, [&, poll, after] {
      if (w.runner().status().t < after) return;
      poll->stop();
      w.runner().setPaused(true);
      QTimer::singleShot(300, &w, [&] {
        try {
          w.saveScreenshot(cl.value("screenshot"));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "impedance-lab: %s\n", e.what());
          QApplication::exit(4);  // as the CLI's "write failed"
          return;
        }
        QApplication::quit();
      });
    });
    poll->start(20);
  }
  return app.exec();
}
