// The main window: lays out the scene, the parameter and stability panels and the plots, and
// connects them to the SimRunner. It owns no physics: the runner's thread steps the simulation;
// a frame timer (16 ms) pulls copies (latest snapshot, new samples) and redraws.
#pragma once

#include <QElapsedTimer>
#include <QMainWindow>
#include <deque>
#include <memory>
#include <optional>

#include "export.h"
#include "implab/sim_runner.h"
#include "run_recorder.h"
#include "video_recorder.h"

class QAction;
class QTabWidget;
class QLabel;
class QTimer;

namespace implab::ui {

class ArmView;
class EnergyPlot;
class HelpOverlay;
class KeptRuns;
class RunsTable;
class MeasureDialog;
class ParameterPanel;
class PlotPanel;
class ScenarioHistory;
class StabilityPanel;
class SweepPanel;
class TimelineBar;
class UndoHistoryDock;
class ReferencePanel;
class StabilityPanel;
class SweepPanel;
class TimelineBar;
class XyPathPlot;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    std::optional<Scenario> scenario;  // else the remembered one, else the paper
    bool use_settings = true;          // read and write QSettings (off in tests and profiling)
    bool start_paused = false;
    QString scenario_file;  // the file `scenario` came from, if any (see scenarioFile())
  };
  static constexpr size_t kMaxRecordedRows = RunRecorder::kMaxRows;  // 3 min, for export
  static constexpr double kFrameSeconds = 0.02;  // Shift+Left/Right: one video frame at 50 fps

  explicit MainWindow(const Options& opts);
  ~MainWindow() override;

  // A frame: pull from the runner, update every view. The frame timer calls it.
  void tick();
  // A new experiment from sc at t = 0 (presets, Open), with a file's scheduled events. Returns
  // false, changing nothing, if invalid.
  bool loadScenario(const Scenario& sc, QString* error = nullptr,
                    std::vector<Event> scheduled = {});
  // Applies a live change made by the user, undoable (Edit > Undo); on refusal shows the reason,
  // keeps the running values and records nothing.
  bool apply(const Scenario& sc);
  // Writes the requested files; throws std::runtime_error. Returns the paths written.
  QStringList exportRun(const ExportRequest& req);
  // What the Export dialog's Save does: exportRun after confirmExport (export.h) against the
  // scenario file, with the outcome in the status bar and a failure in a message box. Returns the
  // paths written (none when declined, refused or failed).
  QStringList exportInteractive(const ExportRequest& req);
  // The scenario file last opened or saved (or named on the command line), which no export may
  // replace; empty when there is none.
  const QString& scenarioFile() const { return scenario_file_; }
  void saveScreenshot(const QString& path);
  // What Export video replays: the one place a replay's inputs come from (today the running
  // scenario from t = 0; the timeline adds the run's events here).
  Replay videoReplay() const;
  void setDark(bool dark);
  void setGhost(bool on);

  SimRunner& runner() { return *runner_; }
  ArmView* armView() const { return view_; }
  ParameterPanel* parameters() const { return params_; }
  PlotPanel* plots() const { return plots_; }
  ReferencePanel* referencePanel() const { return reference_; }
  XyPathPlot* xyPath() const { return xy_; }
  void showXyPath() const;  // brings the XY path's tab to the front
  EnergyPlot* energyPlot() const { return energy_; }
  void showEnergyPlot() const;  // brings the energy plot's tab to the front
  // Tools > Measure impedance…: shows the dialog (made at first use, kept for its last result).
  MeasureDialog* openMeasureDialog();
  StabilityPanel* stability() const { return stability_; }
  SweepPanel* sweep() const { return sweep_; }
  void showSweepMap() const;  // brings the sweep map's tab to the front
  TimelineBar* timelineBar() const { return timeline_; }
  ScenarioHistory* history() const { return history_; }
  UndoHistoryDock* historyDock() const { return history_dock_; }
  const std::deque<Snapshot>& recorded() const { return record_.rows(); }
  // The recorded experiment of the exported rows: the scenario at t = 0 with the duration of the
  // last row, and the events up to it (what `impedance-lab-cli run --scenario RECORD.json` runs).
  Experiment recordedExperiment() const;
  const std::vector<double>& frameMilliseconds() const { return frame_ms_; }
  // Keep this run (K): the recorded experiment, replayed in the background into the kept runs
  // (nothing, with a word in the status bar, before the first step).
  void keepRun();
  KeptRuns* keptRuns() const { return kept_; }
  RunsTable* runsTable() const { return runs_table_; }
  QAction* autoKeepAction() const { return auto_keep_action_; }
  // The scenario file Save writes: the running scenario and the kept runs ("kept_runs").
  std::string scenarioFileText() const;
  // Open: the file's scenario and events, then its kept runs, re-run. Returns false, with the
  // reason, changing nothing, when the file is refused.
  bool openScenarioFile(const QString& path, QString* error = nullptr);
  bool bannerVisible() const;

 protected:
  void closeEvent(QCloseEvent*) override;
  void resizeEvent(QResizeEvent*) override;

 private:
  void applyGhost(bool on);  // the ghost's run and its curves in the plots, on or off
  void buildActions();
  void buildLayout();
  void changeSpeed(int direction);
  void setSpeed(double speed);
  void openScenario();
  void saveScenario();
  void exportDialog();
  void exportVideoDialog();
  void screenshotDialog();
  void loadReferenceDialog();
  void showScenario(const Scenario& sc);  // mirrors sc in every panel
  // apply() with the name the history gives the change ("Paper values"); applyLive() is the live
  // change itself, unrecorded (undo and redo use it).
  bool applyChange(const Scenario& sc, const QString& label);
  bool applyLive(const Scenario& sc);
  void showStatus(const QString& text, int ms);
  void updateStatus(const RunnerStatus& st, const Snapshot& s);
  void updateTimeline(const RunnerFrame& f);
  void stepWhilePaused(long steps);  // Left/Right, Shift+Left/Right

  Options opts_;
  std::unique_ptr<SimRunner> runner_;
  ArmView* view_ = nullptr;
  ParameterPanel* params_ = nullptr;
  StabilityPanel* stability_ = nullptr;
  SweepPanel* sweep_ = nullptr;
  QTabWidget* right_tabs_ = nullptr;  // the plots, the energy plot and the sweep map
  PlotPanel* plots_ = nullptr;
  ReferencePanel* reference_ = nullptr;  // under the plots, while a reference is loaded
  XyPathPlot* xy_ = nullptr;
  EnergyPlot* energy_ = nullptr;
  MeasureDialog* measure_ = nullptr;
  HelpOverlay* help_ = nullptr;
  TimelineBar* timeline_ = nullptr;
  ScenarioHistory* history_ = nullptr;
  UndoHistoryDock* history_dock_ = nullptr;
  QWidget* banner_ = nullptr;
  QLabel* banner_text_ = nullptr;
  QLabel *st_time_, *st_rtf_, *st_fps_, *st_plant_, *st_contact_, *st_force_;
  QAction *run_action_ = nullptr, *dark_action_ = nullptr;
  QAction *keep_action_ = nullptr, *auto_keep_action_ = nullptr;
  KeptRuns* kept_ = nullptr;
  RunsTable* runs_table_ = nullptr;
  QTimer* frame_timer_ = nullptr;
  RunRecorder record_;
  long seen_scenario_serial_ = 0;
  size_t shown_events_ = 0;
  long shown_generation_ = 0;
  double speed_ = 1.0;
  bool dark_ = false;
  std::optional<bool> shown_paused_;  // what the Run/Pause action shows
  long last_trail_step_ = -1000000;
  QElapsedTimer fps_clock_;
  int fps_frames_ = 0;
  double fps_ = 0.0;
  std::vector<double> frame_ms_;
  QString scenario_file_;
};

}  // namespace implab::ui
