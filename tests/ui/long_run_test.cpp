// Long runs: one simulated hour at maximum speed through the whole window (plots, trails, the
// export record) keeps memory flat once its bounded buffers are full. Measured two ways, after ten
// and thirty simulated minutes and at the hour: the heap bytes in use (what the program holds),
// which must plateau, and resident memory, with a generous bound on its growth. Resident memory
// also counts the allocator's free blocks, and how fragmented the heap gets depends on how far the
// window lags the unpaced simulation, so on the machine's load: it cannot carry the tight bound.
#include <gtest/gtest.h>
#include <malloc.h>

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

// Bytes handed out by malloc and not yet freed, both from the arenas and as separate mappings.
double heapInUseMegabytes() {
  const struct mallinfo2 mi = mallinfo2();
  return double(mi.uordblks + mi.hblkhd) / (1 << 20);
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
  double rss_10min = 0.0, hist_10min = 0.0, heap_10min = 0.0, heap_30min = 0.0, hist_30min = 0.0;
  auto historyMegabytes = [&] { return double(w.runner().status().history_bytes) / (1 << 20); };
  // The figures are taken paused, with every sample drained into the window: what the program
  // keeps, not what is in flight from an unpaced simulation thread to a window that a loaded
  // machine starves for a moment (up to SimRunner::kMaxBufferedSamples, 736 bytes each; one
  // second's stall at 50,000 samples a second was 37 MB, and once failed the bound below).
  auto drained = [&](auto&& measure) {
    w.runner().setPaused(true);
    w.runner().sync();
    w.tick();
    QApplication::processEvents();
    measure();
    w.runner().setPaused(false);
  };
  int next_print = 600;
  while (w.runner().status().t < 3600.0) {
    w.tick();
    QApplication::processEvents();
    const double t = w.runner().status().t;
    if (rss_10min == 0.0 && t >= 600.0)
      drained([&] {
        rss_10min = residentMegabytes(), heap_10min = heapInUseMegabytes(),
        hist_10min = historyMegabytes();
      });
    if (heap_30min == 0.0 && t >= 1800.0)
      drained([&] { heap_30min = heapInUseMegabytes(), hist_30min = historyMegabytes(); });
    if (t >= next_print) {
      std::printf("  t = %4d s: resident %.1f MB, heap in use %.1f MB, history %.1f MB\n",
                  next_print, residentMegabytes(), heapInUseMegabytes(), historyMegabytes());
      next_print += 600;
    }
  }
  double rss_hour = 0.0, heap_hour = 0.0, hist_hour = 0.0;
  drained([&] {
    rss_hour = residentMegabytes(), heap_hour = heapInUseMegabytes(),
    hist_hour = historyMegabytes();
  });
  std::printf(
      "resident memory: %.1f MB at 10 min, %.1f MB at 60 min; heap in use %.1f, %.1f, %.1f MB at "
      "10, 30 and 60 min; %zu rows kept for export, %zu plot points; the timeline's history "
      "%.1f MB (%.1f MB at 10 min)\n",
      rss_10min, rss_hour, heap_10min, heap_30min, heap_hour, w.recorded().size(),
      w.plots()->bufferedPoints(), hist_hour, hist_10min);
  // The history grows by design (every keyframe of the hour, within its 200 MB budget); every
  // other buffer is bounded, so memory less the history's own bytes must plateau.
  EXPECT_LT(hist_hour, 200.0);
  EXPECT_LE(w.recorded().size(), MainWindow::kMaxRecordedRows);
  EXPECT_LE(w.plots()->bufferedPoints(),
            PlotPanel::kMaxWholeRunPoints + size_t(PlotPanel::kRecentSeconds * 1000) + 1000);
#ifndef IMPLAB_UNDER_ASAN
  // Heap in use, less the history: it grew at most 16 MB from 10 to 60 min here, and at most 5 MB
  // in the second half hour, a plateau. What remains is what is in flight between the simulation
  // thread and the window when sampled (a few MB either way); the history counts its bytes as the
  // heap spends them (within 0.4% over the hour).
  EXPECT_LT((heap_hour - hist_hour) - (heap_10min - hist_10min), 25.0);
  EXPECT_LT((heap_hour - hist_hour) - (heap_30min - hist_30min), 10.0);
  // Resident memory adds the allocator's free blocks: up to 38 MB more at the hour than at 10 min
  // here with both cores also running a sweep, 25 MB on an idle machine.
  EXPECT_LT((rss_hour - hist_hour) - (rss_10min - hist_10min), 60.0);
#else
  // AddressSanitizer keeps freed blocks in its quarantine (up to 256 MB), so resident memory
  // measures its allocator, not ours; the run still checks every access. The bound is asserted
  // in the normal builds.
  (void)heap_30min, (void)hist_30min;
#endif
}

}  // namespace
}  // namespace implab::ui
