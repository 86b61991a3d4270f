#include "figure.h"

#include <QApplication>
#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QVBoxLayout>

#include "export.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "plot_panel.h"
#include "sweep_map_view.h"

namespace implab::ui {

namespace {
std::vector<RunnerSample> asSamples(const std::vector<Snapshot>& rows) {
  std::vector<RunnerSample> out;
  out.reserve(rows.size());
  for (const Snapshot& s : rows) out.push_back({s, false, {}});
  return out;
}

std::vector<Snapshot> run(const Scenario& sc) {
  Simulator sim(sc);
  std::vector<Snapshot> rows;
  RunOptions opts;
  opts.on_row = [&](const Snapshot& s) { rows.push_back(s); };
  runToEnd(sim, opts);
  return rows;
}

PlotPanel* staticPanel(const Scenario& sc, const std::vector<Snapshot>& rows,
                       PlotPanel::Options opts, QWidget* parent) {
  opts.controls = false;
  auto* panel = new PlotPanel(opts, parent);
  panel->setScenario(sc);
  panel->append(asSamples(rows));
  panel->setWholeRun(true);
  return panel;
}

// Lays the widget out at the figure's size without showing it on any screen, then paints it.
void write(QWidget* w, const QString& path, QSize size, const QString& title) {
  w->setAttribute(Qt::WA_DontShowOnScreen);
  w->resize(size);
  w->show();
  QApplication::processEvents();
  for (PlotPanel* p : w->findChildren<PlotPanel*>()) p->refresh();
  QApplication::processEvents();
  saveFigure(path, size, title, [w](QPainter* painter, const QRectF& target) {
    painter->save();
    painter->scale(target.width() / w->width(), target.height() / w->height());
    w->render(painter, QPoint(), QRegion(), QWidget::DrawChildren);
    painter->restore();
  });
}
}  // namespace

void writeRunFigure(const QString& path, const Scenario& sc, const std::vector<Snapshot>& rows,
                    QSize size) {
  QWidget page;
  page.setStyleSheet("background: white;");
  auto* lay = new QVBoxLayout(&page);
  auto* title = new QLabel(
      QStringLiteral("<b>%1</b> — %2 plant, Mt = %3 kg, Dt = %4 N·s/m, Kt = "
                     "%5 N/m, Ke = %6 N/m, filter %7, wall %8")
          .arg(QString::fromStdString(sc.name), QString::fromStdString(plantDescription(sc)))
          .arg(sc.impedance.mt(0))
          .arg(sc.impedance.dt(0))
          .arg(sc.impedance.kt(0))
          .arg(sc.wall.ke)
          .arg(sc.impedance.enabled ? "on" : "off", sc.wall.enabled ? "on" : "off"),
      &page);
  lay->addWidget(title);
  lay->addWidget(staticPanel(sc, rows, {}, &page), 1);
  write(&page, path, size, QString::fromStdString(sc.name));
}

void writePaperFigure(const QString& path, QSize size) {
  const Scenario with = builtinScenario("paper"), without = builtinScenario("paper-no-impedance");
  QWidget page;
  page.setStyleSheet("background: white;");
  auto* lay = new QVBoxLayout(&page);
  lay->addWidget(new QLabel(
      "<b>Impedance control of a 2-DOF arm against a wall at X = 0.2 m</b> (Ke = 2000 N/m): "
      "with the impedance filter (Mt = 2 kg, Dt = 2 N·s/m, Kt = 90 N/m) and without it",
      &page));
  auto* cols = new QHBoxLayout;
  PlotPanel::Options opts;
  opts.y = false;
  opts.title_suffix = " — with impedance filter";
  cols->addWidget(staticPanel(with, run(with), opts, &page));
  opts.title_suffix = " — without impedance filter";
  cols->addWidget(staticPanel(without, run(without), opts, &page));
  lay->addLayout(cols, 1);
  write(&page, path, size, "paper figure");
}

void writeSweepMap(const QString& path, const SweepSpec& spec, const std::vector<SweepRow>& rows,
                   const std::string& metric, QSize size) {
  SweepMapView view;
  showSweep(view, spec, metric);
  for (const SweepRow& r : rows) setSweepRow(view, spec, r, metric);
  // The base as it ran: "paper, impedance.dt = 30" (the swept keys are the map's axes).
  std::vector<std::string> swept;
  for (const SweepAxis& a : spec.axes) swept.push_back(a.key);
  view.setTitle(
      QString("%1 — %2").arg(QString::fromStdString(metric),
                             QString::fromStdString(describeAgainstBuiltin(spec.base, swept))));
  saveFigure(path, size, QString::fromStdString(metric),
             [&](QPainter* p, const QRectF& r) { view.paintMap(*p, r); });
}

namespace {
QtMessageHandler qt_default_handler = nullptr;
// Qt's debug and warning lines of a headless draw ("XDG_RUNTIME_DIR not set", "This plugin does
// not support propagateSizeHints()") say nothing a user of the CLI can act on and broke -q's
// silence; they are dropped unless IMPLAB_QT_MESSAGES is set. Critical and fatal ones stay.
void headlessMessage(QtMsgType type, const QMessageLogContext& context, const QString& text) {
  if (type == QtCriticalMsg || type == QtFatalMsg ||
      !qEnvironmentVariableIsEmpty("IMPLAB_QT_MESSAGES"))
    qt_default_handler(type, context, text);
}
}  // namespace

std::unique_ptr<QApplication> headlessApplication() {
  static int argc = 1;
  static char name[] = "impedance-lab-cli";
  static char* argv[] = {name, nullptr};
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QtMessageHandler previous = qInstallMessageHandler(headlessMessage);
  if (!qt_default_handler) qt_default_handler = previous;
  return std::make_unique<QApplication>(argc, argv);
}

}  // namespace implab::ui
