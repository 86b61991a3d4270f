#include "main_window.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QCloseEvent>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QStatusBar>
#include <QStyle>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QVBoxLayout>
#include <QtCharts/QChartView>
#include <cmath>

#include "app_settings.h"
#include "arm_view.h"
#include "energy_plot.h"
#include "export.h"
#include "field_shortcuts.h"
#include "help_overlay.h"
#include "implab/atomic_file.h"
#include "implab/kept_runs.h"
#include "implab/scenario_io.h"
#include "kept_runs.h"
#include "measure_dialog.h"
#include "parameter_panel.h"
#include "plot_panel.h"
#include "reference_panel.h"
#include "runs_table.h"
#include "scenario_history.h"
#include "stability_panel.h"
#include "sweep_panel.h"
#include "timeline_bar.h"
#include "undo_history_dock.h"
#include "video_export_dialog.h"
#include "xy_path_plot.h"

namespace implab::ui {

namespace {
constexpr int kFrameMs = 16;
constexpr double kSpeeds[] = {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0};
constexpr long kTrailEverySteps = 50;  // 5 ms of sim time at h = 1e-4

Scenario initialScenario(const MainWindow::Options& o) {
  if (o.scenario) return *o.scenario;
  if (o.use_settings)
    if (auto sc = AppSettings().lastScenario()) return *sc;
  return builtinScenario("paper");
}
}  // namespace

MainWindow::MainWindow(const Options& opts) : opts_(opts), scenario_file_(opts.scenario_file) {
  setWindowTitle(tr("Impedance Lab"));
  const Scenario sc = initialScenario(opts);
  runner_ = std::make_unique<SimRunner>(sc, opts.start_paused);
  buildLayout();
  buildActions();
  if (opts_.use_settings) {
    AppSettings s;
    restoreGeometry(s.geometry());
    restoreState(s.windowState());
    setSpeed(s.speed());
    dark_ = s.dark();
    plots_->setWindowSeconds(s.plotWindow());
  } else {
    setSpeed(1.0);
  }
  setDark(dark_);
  showScenario(sc);
  plots_->setPaused(opts.start_paused);
  frame_timer_ = new QTimer(this);
  frame_timer_->setTimerType(Qt::PreciseTimer);
  connect(frame_timer_, &QTimer::timeout, this, &MainWindow::tick);
  frame_timer_->start(kFrameMs);
  fps_clock_.start();
}

MainWindow::~MainWindow() = default;

// ---------------------------------------------------------------------------------------------
// Layout

void MainWindow::buildLayout() {
  view_ = new ArmView(this);
  plots_ = new PlotPanel(this);
  banner_ = new QWidget(this);
  banner_->setStyleSheet("background: #c0392b; color: white;");
  auto* bl = new QHBoxLayout(banner_);
  banner_text_ = new QLabel(banner_);
  banner_text_->setWordWrap(true);
  banner_text_->setStyleSheet("font-weight: bold;");
  auto* reset = new QPushButton(tr("Reset"), banner_);
  bl->addWidget(banner_text_, 1);
  bl->addWidget(reset);
  banner_->hide();
  connect(reset, &QPushButton::clicked, this, [this] { runner_->reset(); });

  // Beside the scene: the plots, the energy plot (on the plots' time window) and the sweep map
  // as tabs (View > Sweep map, Ctrl+M), so the sliders and the scene stay in view.
  sweep_ = new SweepPanel(this);
  reference_ = new ReferencePanel(this);
  energy_ = new EnergyPlot(this);
  xy_ = new XyPathPlot(this);
  auto* plots_page = new QWidget(this);
  auto* pl = new QVBoxLayout(plots_page);
  pl->setContentsMargins(0, 0, 0, 0);
  pl->setSpacing(0);
  pl->addWidget(plots_, 1);
  pl->addWidget(reference_);
  right_tabs_ = new QTabWidget(this);
  // Under the plots: the kept runs' table (kept_runs.h, runs_table.h).
  kept_ = new KeptRuns(this);
  keep_action_ = new QAction(tr("Keep this run"), this);
  keep_action_->setShortcut(Qt::Key_K);
  keep_action_->setToolTip(tr("Keep the current run as a trace to compare with (K)"));
  auto_keep_action_ = new QAction(tr("Keep at each slider release"), this);
  auto_keep_action_->setCheckable(true);
  runs_table_ = new RunsTable(kept_, keep_action_, auto_keep_action_, this, opts_.use_settings);
  auto* plots_split = new QSplitter(Qt::Vertical, this);
  plots_split->addWidget(plots_page);  // the plots and the reference strip
  plots_split->addWidget(runs_table_);
  plots_split->setStretchFactor(0, 4);
  plots_split->setStretchFactor(1, 1);
  runs_table_->setMinimumHeight(150);
  right_tabs_->addTab(plots_split, tr("Plots"));
  right_tabs_->addTab(xy_, tr("XY path"));
  right_tabs_->addTab(energy_, tr("Energy"));
  right_tabs_->addTab(sweep_, tr("Sweep map"));
  connect(reference_, &ReferencePanel::referenceChanged, this, [this] {
    plots_->setReference(reference_->reference());
    reference_->compareWith(record_.rows(), /*force=*/true);
  });
  connect(plots_, &PlotPanel::windowChanged, energy_, [this](double s, bool whole) {
    energy_->setWindowSeconds(s);
    energy_->setWholeRun(whole);
  });
  connect(energy_, &EnergyPlot::windowChanged, plots_, [this](double s, bool whole) {
    if (plots_->windowSeconds() != s) plots_->setWindowSeconds(s);
    plots_->setWholeRun(whole);
  });
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(view_);
  split->addWidget(right_tabs_);
  split->setStretchFactor(0, 5);
  split->setStretchFactor(1, 6);
  auto* central = new QWidget(this);
  auto* cl = new QVBoxLayout(central);
  cl->setContentsMargins(0, 0, 0, 0);
  cl->setSpacing(0);
  timeline_ = new TimelineBar(this);
  cl->addWidget(banner_);
  cl->addWidget(split, 1);
  cl->addWidget(timeline_);
  setCentralWidget(central);
  connect(timeline_, &TimelineBar::scrubbed, this, [this](long k) { runner_->seek(k); });
  connect(timeline_, &TimelineBar::clearBranchRequested, this, [this] {
    plots_->clearPreviousBranch();
    energy_->clearPreviousBranch();
    timeline_->setPreviousBranch(false);
  });

  params_ = new ParameterPanel(this);
  stability_ = new StabilityPanel(this);
  auto* side = new QWidget(this);
  auto* sl = new QVBoxLayout(side);
  sl->setContentsMargins(0, 0, 0, 0);
  sl->addWidget(params_);
  sl->addWidget(stability_);
  sl->addStretch(1);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(side);
  scroll->setWidgetResizable(true);
  scroll->setMinimumWidth(400);
  auto* dock = new QDockWidget(tr("Parameters"), this);
  dock->setObjectName("parameters");
  dock->setWidget(scroll);
  dock->setFeatures(QDockWidget::DockWidgetMovable | QDockWidget::DockWidgetFloatable);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  connect(sweep_, &SweepPanel::pointChosen, this, &MainWindow::apply);
  connect(kept_, &KeptRuns::changed, this, [this] {
    const std::vector<OverlayTrace> traces = kept_->traces();
    plots_->setKeptRuns(traces);
    xy_->setKeptRuns(traces);
  });
  connect(kept_, &KeptRuns::visibilityChanged, plots_, &PlotPanel::setKeptVisible);
  connect(kept_, &KeptRuns::visibilityChanged, xy_, &XyPathPlot::setKeptVisible);
  connect(plots_, &PlotPanel::keptVisibilityToggled, kept_, &KeptRuns::setVisible);
  connect(params_, &ParameterPanel::sliderReleased, this, [this] {
    if (auto_keep_action_->isChecked()) keepRun();
  });

  st_time_ = new QLabel(this);
  st_rtf_ = new QLabel(this);
  st_fps_ = new QLabel(this);
  st_plant_ = new QLabel(this);
  st_contact_ = new QLabel(this);
  st_force_ = new QLabel(this);
  for (QLabel* l : {st_time_, st_rtf_, st_fps_, st_plant_, st_contact_, st_force_}) {
    l->setMinimumWidth(110);
    l->setContentsMargins(6, 0, 6, 0);  // a long text ("plant: box2d (rigid wall)") met the next
    statusBar()->addPermanentWidget(l);
  }
  connect(statusBar(), &QStatusBar::messageChanged, this, [this](const QString& m) {
    if (m.isEmpty()) statusBar()->setToolTip({});
  });
  help_ = new HelpOverlay(this);

  connect(params_, &ParameterPanel::edited, this, &MainWindow::apply);
  connect(params_, &ParameterPanel::speedChanged, this, &MainWindow::setSpeed);
  connect(params_, &ParameterPanel::ghostToggled, this, &MainWindow::applyGhost);
  connect(params_, &ParameterPanel::paperValuesRequested, this, [this] {
    Scenario sc = builtinScenario("paper");
    const Scenario now = runner_->scenario();
    sc.sim.step = now.sim.step;  // a live change: the run's step and length stay
    sc.sim.duration = now.sim.duration;
    applyChange(sc, tr("Paper values"));
  });
  connect(view_, &ArmView::wallMoved, this, [this](double x, double y) {
    Scenario sc = runner_->scenario();
    sc.wall.x = x;
    sc.wall.y = y;
    apply(sc);
  });
  connect(view_, &ArmView::wallRotated, this, [this](double deg) {
    Scenario sc = runner_->scenario();
    sc.wall.normal_deg = deg;
    apply(sc);
  });
  connect(view_, &ArmView::wallToggled, this, [this] {
    Scenario sc = runner_->scenario();
    sc.wall.enabled = !sc.wall.enabled;
    apply(sc);
  });
  connect(view_, &ArmView::perturbationChanged, this,
          [this](const Perturbation& p) { runner_->setPerturbation(p); });

  history_ = new ScenarioHistory([this](const Scenario& sc) { return applyLive(sc); }, this);
  history_->watchPanel(params_);
  history_->watchDrags(view_);
  // Undo, Export, ... from a field just typed in, not the field's own Ctrl+Z or Ctrl+E.
  (new FieldShortcuts(this))->watch(params_);
  history_dock_ = new UndoHistoryDock(history_->stack(), this);
  // Below the parameters, whose panel scrolls: on the right it took its width from the scene.
  addDockWidget(Qt::LeftDockWidgetArea, history_dock_);
  if (auto* params_dock = findChild<QDockWidget*>("parameters"))
    splitDockWidget(params_dock, history_dock_, Qt::Vertical);
  history_dock_->hide();
}

void MainWindow::buildActions() {
  auto* st = style();
  auto act = [this](const QString& text, QKeySequence key, auto fn, QIcon icon = {}) {
    auto* a = new QAction(icon, text, this);
    a->setShortcut(key);
    a->setShortcutContext(Qt::WindowShortcut);
    connect(a, &QAction::triggered, this, fn);
    addAction(a);
    return a;
  };
  run_action_ = act(
      tr("Run / Pause"), Qt::Key_Space, [this] { runner_->togglePause(); },
      st->standardIcon(QStyle::SP_MediaPlay));
  auto* step = act(
      tr("Step"), Qt::Key_Right, [this] { stepWhilePaused(1); },
      st->standardIcon(QStyle::SP_MediaSeekForward));
  auto* back = act(
      tr("Step back"), Qt::Key_Left, [this] { stepWhilePaused(-1); },
      st->standardIcon(QStyle::SP_MediaSeekBackward));
  const auto frame = [this] {
    return std::max(1L, std::lround(kFrameSeconds / runner_->scenario().sim.step));
  };
  auto* frame_fwd = act(tr("One frame forward"), QKeySequence(Qt::SHIFT | Qt::Key_Right),
                        [this, frame] { stepWhilePaused(frame()); });
  auto* frame_back = act(tr("One frame back"), QKeySequence(Qt::SHIFT | Qt::Key_Left),
                         [this, frame] { stepWhilePaused(-frame()); });
  auto* to_start = act(tr("Go to the start"), Qt::Key_Home, [this] { runner_->seekToStart(); });
  auto* to_latest =
      act(tr("Go to the latest step"), Qt::Key_End, [this] { runner_->seekToLatest(); });
  auto* reset = act(
      tr("Reset"), Qt::Key_Backspace, [this] { runner_->reset(); },
      st->standardIcon(QStyle::SP_MediaSkipBackward));
  auto* slower = act(tr("Slower"), Qt::Key_Minus, [this] { changeSpeed(-1); });
  auto* faster = act(tr("Faster"), Qt::Key_Equal, [this] { changeSpeed(+1); });
  auto* open = act(
      tr("Open scenario…"), QKeySequence::Open, [this] { openScenario(); },
      st->standardIcon(QStyle::SP_DialogOpenButton));
  auto* save = act(
      tr("Save scenario…"), QKeySequence::Save, [this] { saveScenario(); },
      st->standardIcon(QStyle::SP_DialogSaveButton));
  auto* exp = act(tr("Export plots and data…"), QKeySequence(Qt::CTRL | Qt::Key_E),
                  [this] { exportDialog(); });
  auto* video = act(tr("Export video…"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E),
                    [this] { exportVideoDialog(); });
  auto* shot =
      act(tr("Screenshot…"), QKeySequence(Qt::CTRL | Qt::Key_P), [this] { screenshotDialog(); });
  auto* help = act(tr("Keys (F1)"), Qt::Key_F1, [this] { help_->toggle(); });
  keep_action_->setShortcutContext(Qt::WindowShortcut);
  connect(keep_action_, &QAction::triggered, this, &MainWindow::keepRun);
  addAction(keep_action_);
  addAction(auto_keep_action_);
  auto* quit = act(tr("Quit"), QKeySequence::Quit, [this] { close(); });
  auto* fit =
      act(tr("Fit scene"), QKeySequence(Qt::CTRL | Qt::Key_0), [this] { view_->fitWorkspace(); });
  dark_action_ =
      act(tr("Dark theme"), QKeySequence(), [this] { setDark(dark_action_->isChecked()); });
  dark_action_->setCheckable(true);

  QMenu* file = menuBar()->addMenu(tr("&File"));
  for (QAction* a : {open, save, exp, video, shot}) file->addAction(a);
  file->addSeparator();
  file->addAction(tr("Load reference curve…"), this, [this] { loadReferenceDialog(); });
  file->addAction(tr("Clear reference curve"), this, [this] { reference_->clear(); });
  file->addSeparator();
  file->addAction(quit);
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  for (QAction* a : {history_->createUndoAction(this), history_->createRedoAction(this)}) {
    edit->addAction(a);
    addAction(a);
  }
  QMenu* run = menuBar()->addMenu(tr("&Run"));
  for (QAction* a : {run_action_, step, reset, slower, faster}) run->addAction(a);
  run->addSeparator();
  run->addAction(keep_action_);
  run->addAction(auto_keep_action_);
  run->addSeparator();
  for (QAction* a : {back, frame_back, frame_fwd, to_start, to_latest}) run->addAction(a);
  QMenu* presets = menuBar()->addMenu(tr("&Presets"));
  for (const auto& b : builtinScenarios()) {
    const std::string name = b.name;
    presets->addAction(QString::fromStdString(name), this, [this, name] {
      QString err;
      if (!loadScenario(builtinScenario(name), &err)) QMessageBox::warning(this, tr("Preset"), err);
    });
  }
  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(fit);
  auto* sweep = act(tr("Sweep map / plots"), QKeySequence(Qt::CTRL | Qt::Key_M), [this] {
    right_tabs_->setCurrentIndex(
        right_tabs_->currentWidget() == sweep_ ? 0 : right_tabs_->indexOf(sweep_));
  });
  view->addAction(sweep);
  auto* xy = act(tr("XY path / plots"), QKeySequence(Qt::CTRL | Qt::Key_J), [this] {
    right_tabs_->setCurrentIndex(right_tabs_->currentWidget() == xy_ ? 0
                                                                     : right_tabs_->indexOf(xy_));
  });
  view->addAction(xy);
  auto* energy =
      act(tr("Energy plot"), QKeySequence(Qt::CTRL | Qt::Key_G), [this] { showEnergyPlot(); });
  view->addAction(energy);
  view->addAction(dark_action_);
  QAction* history = history_dock_->toggleViewAction();
  history->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_H));
  view->addAction(history);
  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  tools->addAction(act(tr("Measure impedance…"), QKeySequence(Qt::CTRL | Qt::Key_I),
                       [this] { openMeasureDialog(); }));
  QMenu* helpm = menuBar()->addMenu(tr("&Help"));
  helpm->addAction(help);

  QToolBar* bar = addToolBar(tr("Run"));
  bar->setObjectName("toolbar");
  bar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  for (QAction* a : {run_action_, back, step, reset}) bar->addAction(a);
  bar->addSeparator();
  bar->addAction(keep_action_);
  bar->addSeparator();
  bar->addAction(slower);
  bar->addAction(faster);
  bar->addSeparator();
  for (QAction* a : {open, save, exp, video, shot}) bar->addAction(a);
  bar->addSeparator();
  bar->addAction(help);
}

// ---------------------------------------------------------------------------------------------
// Scenario changes

void MainWindow::showScenario(const Scenario& sc) {
  params_->setScenario(sc);
  view_->setScenario(sc);
  plots_->setScenario(sc);
  xy_->setScenario(sc);
  stability_->setScenario(sc);
  sweep_->setLiveScenario(sc);
}

bool MainWindow::apply(const Scenario& sc) { return applyChange(sc, {}); }

bool MainWindow::applyChange(const Scenario& sc, const QString& label) {
  const Scenario before = runner_->scenario();
  if (!applyLive(sc)) return false;
  history_->record(before, sc, label, runner_->status().position_k);
  return true;
}

bool MainWindow::applyLive(const Scenario& sc) {
  try {
    runner_->setScenario(sc);
  } catch (const ScenarioError& e) {
    const Scenario running = runner_->scenario();
    showScenario(running);
    params_->showError(QString::fromStdString(e.what()));
    return false;
  }
  showScenario(sc);
  return true;
}

bool MainWindow::loadScenario(const Scenario& sc, QString* error, std::vector<Event> scheduled) {
  try {
    runner_->restart(sc, std::move(scheduled));
  } catch (const ScenarioError& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
  record_.clear();
  history_->clear();  // a new experiment: undo does not reach into the previous one
  plots_->clear();
  xy_->clear();
  energy_->clear();
  timeline_->setPreviousBranch(false);
  view_->clearTrails();
  showScenario(sc);
  return true;
}

void MainWindow::setSpeed(double speed) {
  speed_ = std::clamp(speed, kSpeeds[0], kSpeeds[std::size(kSpeeds) - 1]);
  runner_->setSpeed(speed_);
  params_->setSpeed(speed_);
}

void MainWindow::changeSpeed(int direction) {
  // The next step of 0.1, 0.2, 0.5, 1, 2, 5, 10 from the current speed.
  if (direction > 0) {
    for (double s : kSpeeds)
      if (s > speed_ * 1.0001) return setSpeed(s);
  } else {
    for (auto it = std::rbegin(kSpeeds); it != std::rend(kSpeeds); ++it)
      if (*it < speed_ * 0.9999) return setSpeed(*it);
  }
}

// ---------------------------------------------------------------------------------------------
// The frame

void MainWindow::tick() {
  QElapsedTimer frame;
  frame.start();
  const RunnerFrame f = runner_->pull();  // samples, latest and status of one instant
  if (f.branch_k >= 0) {                  // the future after branch_k is now the previous branch
    record_.truncateAfter(f.branch_k);
    history_->dropAfter(f.branch_k, runner_->scenario());
    plots_->branchAt(record_.empty() ? 0.0 : record_.rows().back().t);
    xy_->truncateAfter(record_.empty() ? 0.0 : record_.rows().back().t);
    energy_->branchAt(record_.empty() ? 0.0 : record_.rows().back().t);
  }
  const std::vector<RunnerSample>& samples = f.samples;
  for (const RunnerSample& r : samples) {
    if (record_.append(r)) {  // a reset happened
      // (the plots notice a reset themselves, in append, even mid-batch)
      view_->clearTrails();
      last_trail_step_ = -1000000;
    }
    if (r.main.step - last_trail_step_ >= kTrailEverySteps) {
      view_->addTrail(r.main.pd, r.main.pr);
      last_trail_step_ = r.main.step;
    }
  }
  plots_->append(samples);
  xy_->append(samples);
  reference_->compareWith(record_.rows());  // at most every ReferencePanel::kMinUpdateMs
  energy_->append(samples);
  // "Clear previous branch" while there is one: a branch makes one, and a reset (which the plots
  // notice in append) clears it.
  timeline_->setPreviousBranch(plots_->hasPreviousBranch());

  const Snapshot& s = f.latest;
  const RunnerStatus& st = f.status;
  view_->setFrame(s, f.ghost);
  updateTimeline(f);
  plots_->setPaused(st.paused);
  energy_->setPaused(st.paused);
  stability_->setPassivity(s.energy);
  QChartView* refreshed = plots_->refreshNext();
  xy_->refresh();
  // The energy plot only while it shows (its buffers fill all the same), one chart a frame.
  QChartView* energy_refreshed = energy_->isVisible() ? energy_->refreshNext() : nullptr;
  if (st.diverged) {
    banner_text_->setText(tr("The simulation stopped: %1").arg(QString::fromStdString(st.message)));
    banner_->show();
  } else {
    banner_->hide();
  }
  if (st.paused != shown_paused_) {  // the action changes only when the state does
    shown_paused_ = st.paused;
    run_action_->setIcon(
        style()->standardIcon(st.paused ? QStyle::SP_MediaPlay : QStyle::SP_MediaPause));
    run_action_->setText(st.paused ? tr("Run") : tr("Pause"));
  }
  updateStatus(st, s);
  // Paint now, so the frame time includes the drawing.
  view_->repaint();
  if (refreshed) refreshed->viewport()->repaint();
  if (energy_refreshed) energy_refreshed->viewport()->repaint();
  frame_ms_.push_back(frame.nsecsElapsed() * 1e-6);
  if (frame_ms_.size() > 100000) frame_ms_.erase(frame_ms_.begin(), frame_ms_.begin() + 50000);
  ++fps_frames_;
  if (fps_clock_.elapsed() >= 250) {
    fps_ = fps_frames_ * 1000.0 / fps_clock_.restart();
    fps_frames_ = 0;
  }
}

void MainWindow::updateTimeline(const RunnerFrame& f) {
  const RunnerStatus& st = f.status;
  timeline_->setRange(st.start_k, st.latest_k, st.position_k, runner_->scenario().sim.step);
  plots_->setCursor(st.scrubbed() ? std::optional<Snapshot>(f.latest) : std::nullopt);
  energy_->setCursor(st.scrubbed() ? std::optional<Snapshot>(f.latest) : std::nullopt);
  if (st.scenario_serial != seen_scenario_serial_) {  // a seek: the panels show that time's values
    seen_scenario_serial_ = st.scenario_serial;
    showScenario(runner_->scenario());
  }
  if (st.events != shown_events_ || st.generation != shown_generation_) {
    shown_events_ = st.events;
    shown_generation_ = st.generation;
    timeline_->setMarks(TimelineBar::marksOf(runner_->timeline()));
  }
}

void MainWindow::stepWhilePaused(long steps) {
  if (!runner_->status().paused) return;  // the keys step only while paused
  runner_->stepBy(steps);
}

Experiment MainWindow::recordedExperiment() const {
  return runner_->timeline().experiment(record_.lastStep());
}

// The run up to its latest step, as the clock shows it: the rows are 1 ms apart, and a run paused
// at 18.3699 s was kept only to its last row, 18.369 s.
void MainWindow::keepRun() {
  const RunnerStatus st = runner_->status();
  if (st.latest_k <= st.start_k) {  // a run of no steps has nothing to compare
    showStatus(tr("Nothing to keep yet: run the simulation first"), 5000);
    return;
  }
  kept_->keep(runner_->timeline().experiment(st.latest_k));
}

void MainWindow::updateStatus(const RunnerStatus& st, const Snapshot& s) {
  st_time_->setText(tr("t = %1 s").arg(st.t, 0, 'f', 3));
  QString rtf = tr("%1× (set %2×)").arg(st.measured_rtf, 0, 'f', 2).arg(st.speed, 0, 'g', 3);
  if (st.paused) rtf = tr("paused");
  if (st.slow_motion) rtf += tr(" — slow motion: machine too slow");
  st_rtf_->setText(rtf);
  st_rtf_->setStyleSheet(st.slow_motion ? "color: #b9770e; font-weight: bold;" : "");
  st_fps_->setText(tr("%1 fps").arg(fps_, 0, 'f', 0));
  st_plant_->setText(tr("plant: %1").arg(QString::fromStdString(st.plant)));
  st_contact_->setText(s.contact ? tr("in contact") : tr("free"));
  st_force_->setText(tr("|f| = %1 N").arg(s.f.norm(), 0, 'f', 3));
}

void MainWindow::showSweepMap() const { right_tabs_->setCurrentWidget(sweep_); }

void MainWindow::showXyPath() const { right_tabs_->setCurrentWidget(xy_); }
void MainWindow::showEnergyPlot() const { right_tabs_->setCurrentWidget(energy_); }

MeasureDialog* MainWindow::openMeasureDialog() {
  // Non-modal: the run and the window stay usable while it measures a copy of the scenario.
  if (!measure_)
    measure_ = new MeasureDialog([this] { return runner_->scenario(); }, this,
                                 [this] { return scenario_file_; });
  measure_->show();
  measure_->raise();
  measure_->activateWindow();
  return measure_;
}

bool MainWindow::bannerVisible() const { return !banner_->isHidden(); }

void MainWindow::setDark(bool dark) {
  dark_ = dark;
  dark_action_->setChecked(dark);
  view_->setDark(dark);
  plots_->setDark(dark);
  xy_->setDark(dark);
  energy_->setDark(dark);
  // The window's own palette follows, so panels and charts match.
  QPalette pal;
  if (dark) {
    pal.setColor(QPalette::Window, QColor("#2b3036"));
    pal.setColor(QPalette::WindowText, QColor("#e0e3e6"));
    pal.setColor(QPalette::Base, QColor("#1e2227"));
    pal.setColor(QPalette::AlternateBase, QColor("#2b3036"));
    pal.setColor(QPalette::Text, QColor("#e0e3e6"));
    pal.setColor(QPalette::Button, QColor("#353b43"));
    pal.setColor(QPalette::ButtonText, QColor("#e0e3e6"));
    pal.setColor(QPalette::Highlight, QColor("#2e86c1"));
    pal.setColor(QPalette::HighlightedText, Qt::white);
  }
  setPalette(dark ? pal : QApplication::style()->standardPalette());
}

void MainWindow::setGhost(bool on) {
  params_->setGhost(on);  // its check box, without its signal
  applyGhost(on);
}

void MainWindow::applyGhost(bool on) {
  runner_->setGhost(on);
  plots_->setGhostShown(on);
}

// ---------------------------------------------------------------------------------------------
// Files

void MainWindow::openScenario() {
  AppSettings settings;
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open scenario"), settings.lastFolder(), tr("Scenarios (*.json)"));
  if (path.isEmpty()) return;
  settings.setLastFolder(QFileInfo(path).path());
  QString err;
  if (!openScenarioFile(path, &err)) QMessageBox::warning(this, tr("Cannot open scenario"), err);
}

bool MainWindow::openScenarioFile(const QString& path, QString* error) {
  try {
    const std::string file = QFile::encodeName(path).toStdString();
    ExperimentFile loaded = loadExperimentFile(file);  // its events are scheduled, its runs kept
    Experiment& exp = loaded.experiment;
    const std::vector<KeptRunSpec>& kept = loaded.kept;
    QString err;
    if (!loadScenario(exp.scenario, &err, std::move(exp.events)))
      throw ScenarioError("", err.toStdString());
    kept_->clear();
    for (const KeptRunSpec& k : kept) kept_->keep(k.experiment, QString::fromStdString(k.name));
    scenario_file_ = path;
    return true;
  } catch (const ScenarioError& e) {
    if (error) *error = QString::fromStdString(e.what());
    return false;
  }
}

std::string MainWindow::scenarioFileText() const {
  const Scenario sc = runner_->scenario();
  nlohmann::ordered_json j = orderedScenarioJson(sc);
  if (!kept_->runs().empty()) j["kept_runs"] = kept_->toJson(sc);
  return j.dump(2) + "\n";
}

void MainWindow::saveScenario() {
  const QString path =
      chooseSavePath(this, tr("Save scenario"), "scenario.json", tr("Scenarios (*.json)"));
  if (path.isEmpty()) return;
  try {
    writeFileAtomically(QFile::encodeName(path).toStdString(), scenarioFileText());
    scenario_file_ = path;
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Cannot save scenario"), QString::fromStdString(e.what()));
  }
}

QStringList MainWindow::exportRun(const ExportRequest& req) {
  const ExportFiles files = exportFiles(req, !kept_->runs().empty());
  QStringList written;
  const int w = req.png_width;
  // All plots: the time plots stacked on the left, the XY path (equal scales) on the right.
  const QSize all_size(w, int(w * 0.6));
  // The XY path at the charts' scale, one type size across the figure, and beside them: the
  // charts keep their aspect and may take less than their 62 %, and the XY path the rest.
  auto paintAll = [this](QPainter* p, const QRectF& r) {
    QRectF left(r.x(), r.y(), std::round(r.width() * 0.62), r.height());
    const double scale = plots_->renderScale(left, int(plots_->views().size()));
    left.setWidth(plots_->renderedWidth(left));
    plots_->renderTo(p, left);
    xy_->renderTo(p, QRectF(left.right(), r.y(), r.right() - left.right(), r.height()), scale);
  };
  if (!files.plots_png.isEmpty()) {
    savePng(files.plots_png, all_size, paintAll);
    written << files.plots_png;
  }
  if (!files.plots_svg.isEmpty()) {
    saveSvg(files.plots_svg, QSize(1200, 720), req.name, paintAll);
    written << files.plots_svg;
  }
  if (!files.each.empty()) {  // x, y, force, then the XY path
    const auto views = plots_->views();
    for (int i = 0; i < views.size() && i < 3; ++i) {
      auto paint = [this, i](QPainter* p, const QRectF& r) { plots_->renderChartTo(i, p, r); };
      savePng(files.each[size_t(i)].png, plots_->chartFigureSize(QSize(w, w / 3)), paint);
      saveSvg(files.each[size_t(i)].svg, plots_->chartFigureSize(QSize(1200, 400)), req.name,
              paint);
      written << files.each[size_t(i)].png << files.each[size_t(i)].svg;
    }
    // At the scale of the single charts' figures (w × w/3), for the same type size.
    const double xy_scale = plots_->renderScale(
        QRectF(QPointF(0, 0), QSizeF(plots_->chartFigureSize(QSize(w, w / 3)))), 1);
    auto paint_xy = [this, xy_scale, w](QPainter* p, const QRectF& r) {
      xy_->renderTo(p, r, xy_scale * r.width() / w);
    };
    savePng(files.each[3].png, QSize(w, int(w * 0.8)), paint_xy);
    saveSvg(files.each[3].svg, QSize(1000, 800), req.name, paint_xy);
    written << files.each[3].png << files.each[3].svg;
  }
  if (!files.runs_csv.isEmpty()) {  // the kept runs' table beside the figures
    kept_->writeCsv(QFile::encodeName(files.runs_csv).toStdString());
    written << files.runs_csv;
  }
  if (!files.csv.isEmpty()) {
    const std::vector<Snapshot> rows(record_.rows().begin(), record_.rows().end());
    const Experiment exp = recordedExperiment();  // the scenario at t = 0 plus the events
    written << saveRunData(files.csv, exp.scenario, rows, 1e-3, exp.events);
  }
  return written;
}

QStringList MainWindow::exportInteractive(const ExportRequest& req) {
  try {
    QString status;
    if (!confirmExport(this, exportFiles(req, !kept_->runs().empty()).all(), scenario_file_,
                       &status)) {
      showStatus(status, 10000);
      return {};
    }
    const QStringList files = exportRun(req);
    showStatus(tr("Exported %1 files to %2").arg(files.size()).arg(req.folder), 6000);
    return files;
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Export failed"), QString::fromStdString(e.what()));
    return {};
  }
}

void MainWindow::exportDialog() {
  AppSettings settings;
  QDialog dlg(this);
  dlg.setWindowTitle(tr("Export"));
  auto* form = new QFormLayout(&dlg);
  auto* folder = new QLineEdit(settings.lastFolder(), &dlg);
  auto* browse = new QPushButton(tr("…"), &dlg);
  auto* frow = new QHBoxLayout;
  frow->addWidget(folder, 1);
  frow->addWidget(browse);
  form->addRow(tr("Folder"), frow);
  auto* name = new QLineEdit(
      QStringLiteral("run-%1").arg(QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss")), &dlg);
  form->addRow(tr("Run name"), name);
  auto* width = new QSpinBox(&dlg);
  width->setRange(400, 8000);
  width->setValue(1600);
  width->setSuffix(" px");
  form->addRow(tr("PNG width"), width);
  auto* png = new QCheckBox(tr("all plots as one PNG"), &dlg);
  auto* svg = new QCheckBox(tr("all plots as one SVG"), &dlg);
  auto* each = new QCheckBox(tr("each plot (PNG and SVG)"), &dlg);
  auto* data = new QCheckBox(tr("data: CSV (the CLI's columns) and JSON parameters"), &dlg);
  for (QCheckBox* c : {png, svg, data}) c->setChecked(true);
  for (QCheckBox* c : {png, svg, each, data}) form->addRow(c);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, &dlg);
  form->addRow(buttons);
  connect(browse, &QPushButton::clicked, &dlg, [&] {
    const QString d = QFileDialog::getExistingDirectory(&dlg, tr("Folder"), folder->text());
    if (!d.isEmpty()) folder->setText(d);
  });
  connect(buttons, &QDialogButtonBox::accepted, &dlg, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dlg, &QDialog::reject);
  if (dlg.exec() != QDialog::Accepted) return;
  ExportRequest req{folder->text(),   name->text().trimmed(), width->value(),   png->isChecked(),
                    svg->isChecked(), each->isChecked(),      data->isChecked()};
  settings.setLastFolder(req.folder);
  exportInteractive(req);
}

// The recorded experiment (the scenario at t = 0 and every live change), so that the video shows
// the run as it happened.
Replay MainWindow::videoReplay() const {
  const Experiment exp = runner_->timeline().experiment(runner_->timeline().latest_k);
  return Replay{exp.scenario, exp.events};
}

void MainWindow::exportVideoDialog() {
  AppSettings settings;
  VideoExportDialog dlg(videoReplay(), runner_->latest().t, this);
  dlg.setKeep(scenario_file_);
  dlg.setPath(
      settings.lastFolder() +
      QStringLiteral("/run-%1.mp4").arg(QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss")));
  if (dlg.exec() != QDialog::Accepted) return;
  settings.setLastFolder(QFileInfo(QString::fromStdString(dlg.settings().path)).path());
  showStatus(tr("Video written to %1 in %2 s")
                 .arg(QString::fromStdString(dlg.settings().path))
                 .arg(dlg.lastSeconds(), 0, 'f', 1),
             8000);
}

// A message in the status bar, elided to the room left of the permanent read-outs (a long one was
// drawn over them, into "t = 105.289 s"); the whole text is the bar's tooltip while it shows.
void MainWindow::showStatus(const QString& text, int ms) {
  int room = statusBar()->width() - 24;
  for (const QLabel* l : {st_time_, st_rtf_, st_fps_, st_plant_, st_contact_, st_force_})
    room -= l->width() + 8;
  statusBar()->setToolTip(text);
  statusBar()->showMessage(
      statusBar()->fontMetrics().elidedText(text, Qt::ElideRight, std::max(80, room)), ms);
}

void MainWindow::saveScreenshot(const QString& path) {
  const QPixmap shot = grab();
  savePng(path, shot.size(),
          [&](QPainter* p, const QRectF& r) { p->drawPixmap(r, shot, shot.rect()); });
}

void MainWindow::screenshotDialog() {
  const QString path =
      chooseSavePath(this, tr("Screenshot"),
                     QStringLiteral("impedance-lab-%1.png")
                         .arg(QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss")),
                     tr("PNG images (*.png)"));
  if (path.isEmpty()) return;
  try {
    saveScreenshot(path);
    showStatus(tr("Saved %1").arg(path), 5000);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Screenshot failed"), QString::fromStdString(e.what()));
  }
}

void MainWindow::loadReferenceDialog() {
  AppSettings settings;
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Load reference curve"), settings.lastFolder(),
                                   tr("CSV files (*.csv);;All files (*)"));
  if (path.isEmpty()) return;
  settings.setLastFolder(QFileInfo(path).path());
  reference_->loadInteractive(path);  // refused: the reason shows under the plots
}

void MainWindow::resizeEvent(QResizeEvent* e) {
  QMainWindow::resizeEvent(e);
  if (help_->isVisible()) help_->setGeometry(rect());
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (opts_.use_settings)
    AppSettings().save(saveGeometry(), saveState(), runner_->scenario(), speed_, dark_,
                       plots_->windowSeconds());
  e->accept();
}

}  // namespace implab::ui
