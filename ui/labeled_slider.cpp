#include "labeled_slider.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolTip>
#include <algorithm>
#include <cmath>
#include <utility>

namespace implab::ui {

namespace {
constexpr int kSteps = 1000;
constexpr int kHeldDecimals = 17;
constexpr int kMaxShownDecimals = 12;
constexpr double kShownTolerance = 5e-4;  // a field's text within 0.05 % of its value

// QDoubleSpinBox's validator drops the keystroke that takes the number out of range: typing 50000
// into a field whose maximum is 10000 leaves 5000 in it, which Enter then applies. This field keeps
// an out-of-range number as it was typed (Intermediate), so that Enter applies nothing (the spin
// box goes back to its value) and the row can say why.
// It also takes numbers in exponent form (1e6, 2.5E-3), which the spin box's own validator drops
// the 'e' of: typing 1e9 set 19.
// And it shows the value in force, not a rounding that misstates it: with the row's decimals
// when they hold it to 0.05 % (90.00, 126.491 for 126.491106...), else with as many more decimals
// as that takes (0.004 in a field of two decimals read 0.00, though the model ran with 0.004).
// The spin box holds 17 decimals, so that setValue does not round what the row cannot show, and
// Enter on a field left as shown keeps the value held: only a typed number changes it. The
// slider rounds its own values to the row's decimals.
class RangeField : public QDoubleSpinBox {
 public:
  explicit RangeField(QWidget* parent) : QDoubleSpinBox(parent) {
    QDoubleSpinBox::setDecimals(kHeldDecimals);
  }
  void setShownDecimals(int d) {
    shown_ = d;
    lineEdit()->setText(textFromValue(value()));
  }
  int shownDecimals() const { return shown_; }
  QString textFromValue(double v) const override {
    for (int d = shown_;; ++d) {
      QString fixed = locale().toString(v, 'f', d);
      if (!isGroupSeparatorShown() && std::abs(v) >= 1000.0)
        fixed.remove(locale().groupSeparator());
      const double back = locale().toDouble(fixed);
      if (std::abs(back - v) <= kShownTolerance * std::abs(v) || d >= kMaxShownDecimals)
        return fixed;
    }
  }
  QValidator::State validate(QString& input, int& pos) const override {
    const QValidator::State state = QDoubleSpinBox::validate(input, pos);
    if (state != QValidator::Invalid) return state;
    const QString t = input.trimmed();
    bool ok = false;
    const double v = locale().toDouble(t, &ok);
    if (ok)
      return v < minimum() || v > maximum() ? QValidator::Intermediate : QValidator::Acceptable;
    // A number on its way: "1e", "1e-", "-2.5E".
    static const QRegularExpression partial(
        QStringLiteral("^[+-]?[0-9]*[.,]?[0-9]*([eE][+-]?[0-9]*)?$"));
    return partial.match(t).hasMatch() ? QValidator::Intermediate : state;
  }
  double valueFromText(const QString& text) const override {
    if (text == textFromValue(value())) return value();  // as shown: the value held, unrounded
    bool ok = false;
    const double v = locale().toDouble(text.trimmed(), &ok);
    return ok ? v : QDoubleSpinBox::valueFromText(text);
  }

 private:
  int shown_ = 2;
};
}  // namespace

LabeledSlider::LabeledSlider(const QString& name, const QString& unit, double min, double max,
                             bool log_scale, int decimals, QWidget* parent)
    : QWidget(parent),
      name_(new QLabel(name, this)),
      slider_(new QSlider(Qt::Horizontal, this)),
      field_(new RangeField(this)),
      unit_(new QLabel(unit, this)),
      note_(new QLabel(this)),
      min_(min),
      max_(max),
      log_(log_scale) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(0, 1, 0, 1);
  name_->setMinimumWidth(72);
  unit_->setMinimumWidth(44);
  slider_->setRange(0, kSteps);
  field_->setKeyboardTracking(false);  // a typed number applies on Enter or focus-out
  field_->setMinimumWidth(92);
  field_->setAlignment(Qt::AlignRight);
  row->addWidget(name_);
  row->addWidget(slider_, 1);
  row->addWidget(field_);
  row->addWidget(unit_);
  note_->setStyleSheet(QStringLiteral("color: #b9770e;"));  // amber: there is more than the field
  note_->hide();
  row->addWidget(note_);
  reconfigure(name, unit, min, max, log_scale, decimals);
  connect(slider_, &QSlider::valueChanged, this, [this](int pos) {
    // A slider's value in the row's decimals, as the field shows it.
    const double scale = std::pow(10.0, static_cast<RangeField*>(field_)->shownDecimals());
    const double v = std::round(fromSlider(pos) * scale) / scale;
    const QSignalBlocker block(field_);
    field_->setValue(v);
    emit valueChanged(field_->value());
  });
  connect(slider_, &QSlider::sliderReleased, this, &LabeledSlider::released);
  // A typed number outside the range is refused when it is committed (Enter or focus out): the
  // value stays, and the row says why, naming the range.
  connect(field_->findChild<QLineEdit*>(), &QLineEdit::textEdited, this, [this](const QString& t) {
    bool ok = false;
    const double v = QLocale().toDouble(t.trimmed(), &ok);
    const double lo = field_->minimum(), hi = field_->maximum();  // the accepted range
    pending_refusal_ = ok && (v < lo || v > hi)
                           ? QStringLiteral("%1 = %2 %3 is refused: allowed %4 to %5 %3")
                                 .arg(name_->text(), t.trimmed(), unit_->text())
                                 .arg(lo)
                                 .arg(hi)
                           : QString();
  });
  connect(field_, &QDoubleSpinBox::editingFinished, this, [this] {
    if (pending_refusal_.isEmpty()) return;
    const QString reason = std::exchange(pending_refusal_, QString());
    // Said at the field too, where the eye is: the panel's message line may be far below it.
    QToolTip::showText(field_->mapToGlobal(QPoint(0, field_->height())), reason, field_, {}, 6000);
    emit refused(reason);
  });
  connect(field_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
    const QSignalBlocker block(slider_);
    slider_->setValue(toSlider(v));
    emit valueChanged(v);
  });
}

void LabeledSlider::reconfigure(const QString& name, const QString& unit, double min, double max,
                                bool log_scale, int decimals) {
  const QSignalBlocker b1(slider_), b2(field_);
  name_->setText(name);
  unit_->setText(unit);
  min_ = min;
  max_ = max;
  log_ = log_scale && min > 0.0;
  static_cast<RangeField*>(field_)->setShownDecimals(decimals);
  field_->setSingleStep(log_ ? std::pow(10.0, std::floor(std::log10(std::max(min, 1e-12)))) * 1.0
                             : (max - min) / 100.0);
  setAcceptedRange(min, max);
}

void LabeledSlider::setAcceptedRange(double lo, double hi) {
  const QSignalBlocker b(field_);
  field_->setRange(lo, hi);
  const QString unit = unit_->text();
  QString tip = QStringLiteral("%1 to %2 %3").arg(lo).arg(hi).arg(unit);
  if (lo != min_ || hi != max_)
    tip +=
        tr(" (the slider spans %1 to %2 %3; type a value beyond it)").arg(min_).arg(max_).arg(unit);
  field_->setToolTip(tip);
  slider_->setToolTip(field_->toolTip());
}

void LabeledSlider::setExtraWidget(QWidget* w) {
  static_cast<QHBoxLayout*>(layout())->addWidget(w);
}

void LabeledSlider::setNote(const QString& note, const QString& tooltip) {
  note_->setText(note);
  note_->setToolTip(tooltip);
  note_->setVisible(!note.isEmpty());
}

QString LabeledSlider::note() const { return note_->text(); }

double LabeledSlider::value() const { return field_->value(); }

void LabeledSlider::setValue(double v) {
  const QSignalBlocker b1(slider_), b2(field_);
  field_->setValue(v);
  slider_->setValue(toSlider(v));
}

int LabeledSlider::toSlider(double v) const {
  double f = 0.0;
  if (log_) {
    f = (std::log(std::max(v, min_)) - std::log(min_)) / (std::log(max_) - std::log(min_));
  } else {
    f = (v - min_) / (max_ - min_);
  }
  return static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * kSteps));
}

double LabeledSlider::fromSlider(int pos) const {
  const double f = double(pos) / kSteps;
  if (log_) return std::exp(std::log(min_) + f * (std::log(max_) - std::log(min_)));
  return min_ + f * (max_ - min_);
}

}  // namespace implab::ui
