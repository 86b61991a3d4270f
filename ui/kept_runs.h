// The kept runs: runs the user keeps to compare with the live one ("Keep this run", K). A kept
// run is its experiment (the scenario at t = 0 and the events of the recorded run, what
// MainWindow::recordedExperiment() gives), replayed headlessly on a background thread with core's
// runToEnd: the replay is deterministic, so its rows are the rows the user saw, and its metrics
// are core's one definition (metrics.h), the numbers `impedance-lab-cli run` prints for the same
// experiment. Replays run one after another in the order kept, so kept runs appear in that order.
//
// Its default name lists the parameters, at the end of the run, that differ from the paper
// scenario ("Kt=45 Dt=20"; "paper" when none do), and a parameter changed during the run by its
// change instead ("Kt 90→45 @6.01 s"; "… +2 changes" for more): the metrics of a run whose gains
// changed half-way are not those of its final values (an impact before the change is the old
// gains'). A run's start is t = 0 or its last reset; a change at its start is its initial value.
// The run's length is not a parameter here: the table shows it in a column of its own, since the
// live run goes on past sim.duration and a run's metrics depend on how long it ran.
#pragma once

#include <QObject>
#include <QThreadPool>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "implab/event.h"
#include "implab/kept_runs.h"
#include "implab/metrics.h"
#include "overlay_trace.h"

namespace implab::ui {

// A parameter that changed during a kept run: a live change after the run's start.
struct ParameterChange {
  double t = 0.0;           // the run's clock at the row after which it took effect [s]
  std::string key;          // dotted, impedance.kt
  nlohmann::json from, to;  // as getParameter gives them
};

struct KeptRun {
  int id = 0;
  QString name;
  Experiment experiment;  // what is replayed
  Scenario final_values;  // the parameters in force at the end (the name, the table's columns)
  std::vector<ParameterChange> changes;  // during the run, in time order (the name, the marks)
  RunMetrics metrics;                    // core's metrics of the replay
  double length_s = 0.0;  // the time span the metrics cover: the replay's clock at its end [s]
  std::shared_ptr<const std::vector<OverlayPoint>> points;  // one per ms, since the last reset
  QColor colour;
  bool visible = true;
};

class KeptRuns : public QObject {
  Q_OBJECT
 public:
  static constexpr double kRowSeconds = 1e-3;  // the overlay's row interval, the recorder's [s]
  static constexpr size_t kMaxPoints = 180000;

  explicit KeptRuns(QObject* parent = nullptr);
  ~KeptRuns() override;  // stops and waits for the replay in progress

  // The replay, synchronously (the background job and the tests call it). Throws ScenarioError.
  static KeptRun replay(const Experiment& exp, const std::atomic<bool>* cancel = nullptr);
  // The parameters of sc that differ from the paper's (sim.duration left out): Kt, Dt, Mt, Ke,
  // Be, Kp, Kv first, then the others in table order.
  static std::vector<std::pair<std::string, nlohmann::json>> differingParameters(
      const Scenario& sc);
  // The parameter changes of exp after its run's start (t = 0 or its last reset), one per key
  // whose value an event changes, in the events' order.
  static std::vector<ParameterChange> changesDuring(const Experiment& exp);
  static QString defaultName(const Scenario& final_values,
                             const std::vector<ParameterChange>& changes = {});
  static QString changeText(const ParameterChange& c);  // "Kt 90→45 @6.01 s"
  // The changes of one key, a line each ("90 → 45 at 6.0056 s"); empty when it did not change.
  static QString changesOf(const KeptRun& run, const std::string& key);
  static QString shortLabel(const std::string& key);  // impedance.kt → "Kt"; others as they are
  static QString valueText(const nlohmann::json& v);  // compact: 45, 0.125, (45, 90), on
  static QColor paletteColour(int index);             // Okabe–Ito, yellow and black last

  // Replays exp on the background thread and appends it when done (added()); name empty: the
  // default name.
  void keep(const Experiment& exp, const QString& name = {});
  int pending() const { return pending_; }
  const std::vector<KeptRun>& runs() const { return runs_; }
  const KeptRun* find(int id) const;
  void remove(int id);
  void rename(int id, const QString& name);
  void setVisible(int id, bool visible);
  void clear();  // also drops replays not yet done

  // The parameter keys of the table: the union over kept runs of differingParameters and of the
  // keys changed during the run, in that order.
  std::vector<std::string> parameterColumns() const;
  static const std::vector<std::string>& metricColumns();  // the table's metrics, in order
  std::vector<OverlayTrace> traces() const;
  // The table as CSV: name,status,length_s,<parameter keys>,<metric columns>; numbers as the sweep
  // CSV writes them, empty metric fields for empty values. writeCsv uses core's one output writer.
  std::string csv() const;
  void writeCsv(const std::string& path) const;
  // The "kept_runs" entries for a scenario file whose scenario is base.
  nlohmann::ordered_json toJson(const Scenario& base) const;

 signals:
  void changed();  // a run added, removed or renamed, or the list cleared
  void visibilityChanged(int id, bool visible);
  void pendingChanged(int pending);
  void failed(const QString& message);

 private:
  std::vector<KeptRun> runs_;
  QThreadPool pool_;  // one thread: replays in order
  std::shared_ptr<std::atomic<bool>> cancel_;
  int next_id_ = 1, next_colour_ = 0, pending_ = 0;
  long generation_ = 0;  // clear() makes replays in flight stale
};

}  // namespace implab::ui
