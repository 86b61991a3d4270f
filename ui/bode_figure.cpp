#include "bode_figure.h"

#include <QApplication>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QLogValueAxis>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>

#include "chart_style.h"
#include "export.h"

namespace implab::ui {

namespace {
QLogValueAxis* logAxis(const QString& title) {
  auto* a = new QLogValueAxis;
  a->setTitleText(title);
  a->setBase(10.0);
  a->setLabelFormat("%g");
  a->setMinorTickCount(8);
  return a;
}

// Phase in degrees, continuous along the frequencies (as the CSV's).
std::vector<double> unwrappedPhase(const std::vector<std::complex<double>>& z) {
  std::vector<double> out;
  for (const auto& v : z) {
    double p = std::arg(v) * (180.0 / M_PI);
    if (!out.empty()) {
      while (p - out.back() > 180.0) p -= 360.0;
      while (p - out.back() < -180.0) p += 360.0;
    }
    out.push_back(p);
  }
  return out;
}

struct Curve {
  QString name;
  QColor colour;
  Qt::PenStyle style;
  std::complex<double> BodePoint::*field;
};
}  // namespace

BodePlot::BodePlot(const ImpedanceMeasurement& m, QWidget* parent) : QWidget(parent) {
  auto* lay = new QVBoxLayout(this);
  const char* axis = m.probe.direction(0) != 0.0 ? "X" : "Y";
  auto* title = new QLabel(
      QStringLiteral("<b>Achieved impedance along %1</b> (%2 probe, %3 N; wall off, Pd held) — "
                     "fitted M̂ = %4 kg, D̂ = %5 N·s/m, K̂ = %6 N/m (r² = %7) against the target "
                     "Mt = %8 kg, Dt = %9 N·s/m, Kt = %10 N/m")
          .arg(axis, m.probe.kind == ProbeKind::kStep ? "step" : "chirp")
          .arg(m.probe.amplitude)
          .arg(m.fit.m, 0, 'g', 4)
          .arg(m.fit.d, 0, 'g', 4)
          .arg(m.fit.k, 0, 'g', 4)
          .arg(m.fit.r2, 0, 'f', 4)
          .arg(m.target_m)
          .arg(m.target_d)
          .arg(m.target_k),
      this);
  title->setWordWrap(true);
  lay->addWidget(title);

  const Curve curves[] = {
      {"achieved (DFT of the run)", colours::kActual, Qt::SolidLine, &BodePoint::achieved},
      {"target 1/(Mt s² + Dt s + Kt)", colours::kDesired, Qt::DashLine, &BodePoint::target},
      {"fitted 1/(M̂ s² + D̂ s + K̂)", colours::kModified, Qt::DotLine, &BodePoint::fitted}};
  QChart* mag = makeChart("Admittance magnitude |x/F|");
  QChart* phase = makeChart("Phase");
  double lo = 1e300, hi = 0.0;
  for (const Curve& c : curves) {
    std::vector<std::complex<double>> z;
    for (const BodePoint& p : m.bode) z.push_back(p.*(c.field));
    const std::vector<double> ph = unwrappedPhase(z);
    auto* sm = makeSeries(c.name, c.colour, c.style, 2.0);
    auto* sp = makeSeries(c.name, c.colour, c.style, 2.0);
    for (size_t i = 0; i < m.bode.size(); ++i) {
      const double a = std::abs(z[i]);
      if (!std::isfinite(a) || a <= 0.0 || !std::isfinite(ph[i])) continue;  // log axis: > 0
      lo = std::min(lo, a);
      hi = std::max(hi, a);
      sm->append(m.bode[i].frequency_hz, a);
      sp->append(m.bode[i].frequency_hz, ph[i]);
    }
    mag->addSeries(sm);
    phase->addSeries(sp);
  }
  const double f0 = m.bode.empty() ? 0.1 : m.bode.front().frequency_hz;
  const double f1 = m.bode.empty() ? 50.0 : m.bode.back().frequency_hz;
  auto* fx_mag = logAxis("frequency [Hz]");
  fx_mag->setRange(f0, f1);
  auto* y_mag = logAxis("|x/F| [m/N]");
  if (hi > 0.0)
    y_mag->setRange(std::pow(10.0, std::floor(std::log10(lo))),
                    std::pow(10.0, std::ceil(std::log10(hi))));
  mag->addAxis(fx_mag, Qt::AlignBottom);
  mag->addAxis(y_mag, Qt::AlignLeft);
  auto* fx_ph = logAxis("frequency [Hz]");
  fx_ph->setRange(f0, f1);
  QValueAxis* y_ph = makeAxis("phase [deg]");
  y_ph->setRange(-270.0, 45.0);
  y_ph->setTickCount(8);
  phase->addAxis(fx_ph, Qt::AlignBottom);
  phase->addAxis(y_ph, Qt::AlignLeft);
  for (QAbstractSeries* s : mag->series()) {
    s->attachAxis(fx_mag);
    s->attachAxis(y_mag);
  }
  for (QAbstractSeries* s : phase->series()) {
    s->attachAxis(fx_ph);
    s->attachAxis(y_ph);
  }
  for (QChart* c : {mag, phase}) {
    applyChartTheme(c, false);
    auto* view = new QChartView(c, this);
    view->setRenderHint(QPainter::Antialiasing);
    lay->addWidget(view, 1);
  }
}

void writeBodeFigure(const QString& path, const ImpedanceMeasurement& m, QSize size) {
  BodePlot page(m);
  page.setStyleSheet("background: white;");
  page.setAttribute(Qt::WA_DontShowOnScreen);
  page.resize(size);
  page.show();
  QApplication::processEvents();
  saveFigure(path, size, "impedance measurement", [&page](QPainter* painter, const QRectF& target) {
    painter->save();
    painter->scale(target.width() / page.width(), target.height() / page.height());
    page.render(painter, QPoint(), QRegion(), QWidget::DrawChildren);
    painter->restore();
  });
}

}  // namespace implab::ui
