// The parameter panel: a row per gain (Mt, Dt, Kt, Ke, Be, Kp, Kv), the wall's position and angle,
// the speed, and the toggles (impedance filter, wall, plant, ghost). Each control changes its own
// field of a copy of the scenario, which is emitted whole (edited); the main window hands it to
// the simulation, which validates, and calls showError() when a value is refused. Fields a
// control cannot show (ranges beyond its slider, per-axis gains) are never touched by others.
// "Live changes" sets live.policy with its rate (slew) or τ (filter): how a value changed during a
// run travels to its new value (live_policy.h).
#pragma once

#include <QWidget>

#include "implab/scenario.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTimer;
class QPushButton;

namespace implab::ui {

class LabeledSlider;

class ParameterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterPanel(QWidget* parent = nullptr);
  void setScenario(const Scenario& sc);  // mirrors the values, silently
  const Scenario& scenario() const { return sc_; }
  void setSpeed(double speed);
  void setGhost(bool on);
  static constexpr double kErrorSeconds = 12.0;
  void showError(const QString& message);  // empty clears; it clears itself after kErrorSeconds

  // For tests and the keyboard shortcuts.
  LabeledSlider* kt() const { return kt_; }
  LabeledSlider* speed() const { return speed_; }
  QCheckBox* wallToggle() const { return wall_on_; }
  QComboBox* livePolicy() const { return live_policy_; }
  QDoubleSpinBox* liveValue() const { return live_value_; }

 signals:
  void edited(const implab::Scenario& sc);
  void speedChanged(double speed);
  void ghostToggled(bool on);
  void paperValuesRequested();
  // A parameter slider (not the speed) was let go, after its last edited().
  void sliderReleased();

 private:
  void build();
  void showDampingAsRatio(bool ratio);
  void refreshDamping();
  QWidget* buildLivePolicy(QWidget* parent);
  void refreshLivePolicy();

  Scenario sc_;
  bool damping_as_ratio_ = false;
  LabeledSlider *mt_, *dt_, *kt_, *ke_, *be_, *kp_, *kv_, *wall_x_, *wall_angle_, *speed_;
  QCheckBox *impedance_on_, *wall_on_, *ratio_mode_, *ghost_;
  QComboBox* plant_;
  QComboBox* live_policy_;
  QDoubleSpinBox* live_value_;
  QLabel* error_;
  QTimer* error_timer_;  // hides error_ kErrorSeconds after it was shown
};

}  // namespace implab::ui
