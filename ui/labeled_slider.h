// One parameter row: name, slider, numeric field and unit. A logarithmic slider for quantities
// that span decades (stiffness, damping, speed). valueChanged is emitted for user edits only;
// setValue() from code is silent, so a panel can mirror the simulation without echoes.
#pragma once

#include <QWidget>

class QDoubleSpinBox;
class QLabel;
class QSlider;

namespace implab::ui {

class LabeledSlider : public QWidget {
  Q_OBJECT
 public:
  LabeledSlider(const QString& name, const QString& unit, double min, double max, bool log_scale,
                int decimals, QWidget* parent = nullptr);
  double value() const;
  void setValue(double v);  // silent
  // Changes what the row shows (e.g. damping as D or as ζ); silent. The field then accepts the
  // slider's span, until setAcceptedRange says otherwise.
  void reconfigure(const QString& name, const QString& unit, double min, double max, bool log_scale,
                   int decimals);
  // What the field accepts when typed (the model's range, wider than the slider's span, whose
  // ends then hold the values beyond it); a number outside is refused naming this range.
  void setAcceptedRange(double lo, double hi);
  QSlider* slider() const { return slider_; }
  QDoubleSpinBox* field() const { return field_; }
  void setExtraWidget(QWidget* w);  // e.g. a 'critical' button after the unit
  // A short note after the unit, with its tooltip (a per-axis value the field does not show:
  // "y 30"); empty: none.
  void setNote(const QString& note, const QString& tooltip = {});
  QString note() const;

 signals:
  void valueChanged(double value);
  // A typed value outside the row's range was refused; the text says why.
  void refused(const QString& reason);
  // The user let go of the slider (the end of a drag), after its last valueChanged.
  void released();

 private:
  int toSlider(double v) const;
  double fromSlider(int pos) const;

  QLabel* name_;
  QSlider* slider_;
  QDoubleSpinBox* field_;
  QLabel* unit_;
  QLabel* note_;
  double min_, max_;  // the slider's span; the field's own range is what it accepts
  bool log_;
  QString pending_refusal_;  // an out-of-range number typed and not yet committed
};

}  // namespace implab::ui
