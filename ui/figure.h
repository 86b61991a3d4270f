// Headless figures of whole runs, drawn by the same charts as the live plots (PlotPanel):
//   `impedance-lab-cli run ... --plot FILE` and `impedance-lab-cli figure paper --out FILE`.
// Need a QApplication (the offscreen platform will do).
#pragma once

#include <QSize>
#include <QString>
#include <vector>

#include "implab/scenario.h"
#include "implab/simulator.h"

namespace implab::ui {

// X, Y and force of one run.
void writeRunFigure(const QString& path, const Scenario& sc, const std::vector<Snapshot>& rows,
                    QSize size = {1200, 1000});

// The paper's figures side by side: positions and force with the impedance filter (left) and
// without it (right), from the built-in paper and paper-no-impedance scenarios.
void writePaperFigure(const QString& path, QSize size = {1600, 900});

}  // namespace implab::ui
