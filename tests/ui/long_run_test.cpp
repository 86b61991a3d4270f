// Long runs: one simulated hour at maximum speed through the whole window (plots, trails, the
// export record) keeps memory flat once its bounded buffers are full. Measured as resident memory
// after ten simulated minutes and at the hour, with a generous bound on the growth.
#include <gtest/gtest.h>

#include <QApplication>
#include <QFile>
#include <cstdio>

#include "implab/scenario_io.h"
#include "main_window.h"
#include "plot_panel.h"

#if defined(__SANITIZE_ADDRESS__)
#define IMPLAB_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IMPLAB_UNDER_ASAN 1
#endif
#endif

namespace implab::ui {
namespace {

double residentMegabytes() {
  QFile f("/proc/self/status");
  if (!f.open(QIODevice::ReadOnly)) return 0.0;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ')[0].toDouble() / 1024.0;
  return 0.0;
}

TEST(LongRun, OneSimulatedHourKeepsMemoryFlat) {
  MainWindow::Options o;
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 1e6;
  o.scenario = sc;
  o.use_settings = false;
  MainWindow w(o);
  w.resize(1400, 900);
  w.show();
  w.runner().setUnpaced(true);
  double rss_10min = 0.0, rss_30min = 0.0, hist_10min = 0.0, hist_30min = 0.0;
  auto historyMegabytes = [&] { return double(w.runner().status().history_bytes) / (1 << 20); };
  int next_print = 600;
  while (w.runner().status().t < 3600.0) {
    w.tick();
    QApplication::processEvents();
    const double t = w.runner().status().t;
    if (rss_10min == 0.0 && t >= 600.0)
      rss_10min = residentMegabytes(), hist_10min = historyMegabytes();
    if (rss_30min == 0.0 && t >= 1800.0)
      rss_30min = residentMegabytes(), hist_30min = historyMegabytes();
    if (t >= next_print) {
      std::printf("  t = %4d s: %.1f MB\n", next_print, residentMegabytes());
      next_print += 600;
    }
  }
  w.tick();
  const double rss_hour = residentMegabytes(), hist_hour = historyMegabytes();
  std::printf(
      "resident memory: %.1f MB at 10 min, %.1f MB at 60 min; %zu rows kept for export, "
      "%zu plot points; the timeline's history %.1f MB (%.1f MB at 10 min)\n",
      rss_10min, rss_hour, w.recorded().size(), w.plots()->bufferedPoints(), hist_hour, hist_10min);
  // The history grows by design (every keyframe of the hour, within its 200 MB budget); every
  // other buffer is bounded, so memory less the history's own bytes must plateau.
  EXPECT_LT(hist_hour, 200.0);
  EXPECT_LE(w.recorded().size(), MainWindow::kMaxRecordedRows);
  EXPECT_LE(w.plots()->bufferedPoints(),
            PlotPanel::kMaxWholeRunPoints + size_t(PlotPanel::kRecentSeconds * 1000) + 1000);
#ifndef IMPLAB_UNDER_ASAN
  EXPECT_LT((rss_hour - hist_hour) - (rss_10min - hist_10min), 40.0);
  // and the second half hour far less: a plateau
  EXPECT_LT((rss_hour - hist_hour) - (rss_30min - hist_30min), 15.0);
#else
  // AddressSanitizer keeps freed blocks in its quarantine (up to 256 MB), so resident memory
  // measures its allocator, not ours; the run still checks every access. The bound is asserted
  // in the normal builds.
  (void)rss_30min, (void)hist_30min;
#endif
}

}  // namespace
}  // namespace implab::ui
