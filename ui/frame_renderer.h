// One video frame of a run, drawn offscreen by the desktop program's own widgets: a header (the
// scenario, its plant and gains, the sim time and a bar of the video's progress), the scene
// (ArmView::paintScene: the arm, the wall, the force arrow with its scale) and, in the
// scene+plots layout, the plots (PlotPanel::renderTo) growing across the video's time range.
//
// Layouts are designed for a 720 px high frame and scaled to the frame's height (painting is
// vector, so a 1080p frame is as sharp as a 720p one), down to kMinScale for small frames.
// Needs a QApplication (the offscreen platform will do) and runs on its thread.
#pragma once

#include <QImage>
#include <QRect>
#include <QSize>
#include <memory>
#include <vector>

#include "implab/scenario.h"
#include "implab/sim_runner.h"
#include "implab/video.h"

class QPainter;
class QWidget;

namespace implab::ui {

class ArmView;
class PlotPanel;

class FrameRenderer {
 public:
  static constexpr double kDesignHeight = 720.0;  // [px] the layout's own height
  static constexpr double kMinScale = 0.6;

  // The plots' time axis spans [t0, t1] [s], the video's range.
  FrameRenderer(const Scenario& sc, QSize size, VideoLayout layout, double t0, double t1);
  ~FrameRenderer();
  FrameRenderer(const FrameRenderer&) = delete;
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  // A change of the scenario during the run (the wall moved, a gain changed).
  void setScenario(const Scenario& sc);
  // Every step's snapshot, in order: plot points are taken every 1 ms, trail points every 5 ms,
  // as the desktop program takes them.
  void add(const Snapshot& s);
  // The frame of the latest snapshot added: QImage::Format_RGB32, the frame's size.
  const QImage& render();
  // The plots of the scene+plots layout (nullptr in the others), for tests.
  const PlotPanel* plotPanel() const { return plot_panel_; }

 private:
  void drawHeader(QPainter& p);

  Scenario sc_;
  VideoLayout layout_;
  double t0_, t1_;
  double scale_ = 1.0;             // frame pixels per layout pixel
  QRect header_, scene_, plots_;   // in layout pixels
  std::unique_ptr<QWidget> page_;  // never on screen: holds the widgets at the layout's size
  ArmView* arm_ = nullptr;
  PlotPanel* plot_panel_ = nullptr;  // only in the scene+plots layout
  QImage image_;
  Snapshot last_;
  std::vector<RunnerSample> pending_;        // plot points since the last frame
  long plot_every_ = 10, trail_every_ = 50;  // [steps]
};

}  // namespace implab::ui
