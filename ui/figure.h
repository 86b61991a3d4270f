// Headless figures of whole runs, drawn by the same charts as the live plots (PlotPanel):
//   `impedance-lab-cli run ... --plot FILE` and `impedance-lab-cli figure paper --out FILE`.
// Need a QApplication (the offscreen platform will do).
#pragma once

#include <QSize>
#include <QString>
#include <memory>
#include <vector>

#include "implab/scenario.h"
#include "implab/simulator.h"
#include "implab/sweep.h"

class QApplication;

namespace implab::ui {

// X, Y and force of one run.
void writeRunFigure(const QString& path, const Scenario& sc, const std::vector<Snapshot>& rows,
                    QSize size = {1200, 1000});

// The paper's figures side by side: positions and force with the impedance filter (left) and
// without it (right), from the built-in paper and paper-no-impedance scenarios.
void writePaperFigure(const QString& path, QSize size = {1600, 900});

// A sweep's map of `metric`: a heatmap for two swept keys, a line for one (the caller checks
// that the sweep is a grid of one or two numeric keys); rows as runSweep delivered them.
void writeSweepMap(const QString& path, const SweepSpec& spec, const std::vector<SweepRow>& rows,
                   const std::string& metric, QSize size = {1100, 900});

// A QApplication for drawing without a display (the offscreen platform unless one is chosen),
// for the CLI's figures.
std::unique_ptr<QApplication> headlessApplication();

}  // namespace implab::ui
