#include "stability_panel.h"

#include <QGridLayout>
#include <QGroupBox>
#include <QLabel>
#include <QVBoxLayout>
#include <algorithm>

namespace implab::ui {

namespace {
const char* const kRows[] = {"free space ωn", "free space ζ",       "contact ωn",
                             "contact ζ",     "inner poles",        "Kv·h (< 2)",
                             "ωn·h (< 2)",    "inner radius (< 1)", "filter radius (< 1)"};

QString num(double v, int digits = 4) { return QString::number(v, 'g', digits); }

QString pole(std::complex<double> p) {
  if (p.imag() == 0.0) return num(p.real(), 5);
  return QStringLiteral("%1 %2 %3j")
      .arg(num(p.real(), 5), p.imag() < 0 ? "−" : "+", num(std::abs(p.imag()), 5));
}
}  // namespace

StabilityPanel::StabilityPanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  root->setContentsMargins(6, 0, 6, 6);
  auto* box = new QGroupBox(tr("Stability (along the wall's normal)"), this);
  auto* grid = new QGridLayout(box);
  grid->setVerticalSpacing(2);
  int r = 0;
  for (const char* name : kRows) {
    auto* value = new QLabel(box);
    value->setTextInteractionFlags(Qt::TextSelectableByMouse);
    value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    grid->addWidget(new QLabel(QString::fromUtf8(name), box), r, 0);
    grid->addWidget(value, r, 1);
    cells_.append({QString::fromUtf8(name), value});
    ++r;
  }
  verdict_ = new QLabel(box);
  verdict_->setWordWrap(true);
  verdict_->setMargin(6);
  grid->addWidget(verdict_, r++, 0, 1, 2);
  passivity_ = new QLabel(box);
  passivity_->setWordWrap(true);
  passivity_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  passivity_->setToolTip(
      tr("Over the last %1 s, did the loop give out more energy than it held at the window's "
         "start (by more than %2 mJ)? A sudden stiffening (Kt raised while pressed) does.")
          .arg(kPassivityWindow)
          .arg(1e3 * kPassivityTolerance));
  grid->addWidget(passivity_, r, 0, 1, 2);
  setPassivity(EnergyFigures{});
  root->addWidget(box);
}

QString StabilityPanel::text(const QString& row) const {
  for (const auto& [name, label] : cells_)
    if (name == row) return label->text();
  return {};
}

void StabilityPanel::setScenario(const Scenario& sc) {
  report_ = analyzeStability(sc);
  const StabilityReport& s = report_;
  const QString values[] = {num(s.free_space.wn) + " rad/s",
                            num(s.free_space.zeta),
                            num(s.contact.wn) + " rad/s",
                            num(s.contact.zeta),
                            pole(s.inner_poles[0]) + ", " + pole(s.inner_poles[1]) + " 1/s",
                            num(s.kv_h),
                            num(s.contact_wn_h),
                            num(s.inner_radius, 6),
                            s.filter_radius_free == 0.0
                                ? tr("— (filter off)")
                                : num(std::max(s.filter_radius_free, s.filter_radius_contact), 6)};
  for (int i = 0; i < cells_.size(); ++i) cells_[i].second->setText(values[i]);
  const char* colours[] = {"#1e8449", "#b9770e", "#c0392b"};
  const char* words[] = {"stable", "caution", "unstable"};
  const int v = static_cast<int>(s.verdict);
  verdict_->setText(
      QStringLiteral("<b>%1</b>: %2").arg(words[v], QString::fromStdString(s.reason)));
  verdict_->setStyleSheet(
      QStringLiteral("color: white; background: %1; border-radius: 4px;").arg(colours[v]));
}

void StabilityPanel::setPassivity(const EnergyFigures& e) {
  if (e.nonpassive_t == passivity_t_) return;  // once per change, not per frame
  passivity_t_ = e.nonpassive_t;
  if (e.nonpassive_t < 0.0) {
    passivity_->setText(tr("Passivity: ok"));
    passivity_->setStyleSheet("color: #1e8449; padding: 2px 6px;");
  } else {
    passivity_->setText(tr("Passivity: non-passive at t = %1 s").arg(e.nonpassive_t, 0, 'f', 4));
    passivity_->setStyleSheet(
        "color: white; background: #c0392b; border-radius: 4px; padding: 4px 6px; "
        "font-weight: bold;");
  }
}

QString StabilityPanel::passivityText() const { return passivity_->text(); }

}  // namespace implab::ui
