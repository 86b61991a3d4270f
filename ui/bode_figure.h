// The Bode plot of an impedance measurement (core's impedance_measurement.h), drawn headless for
// `impedance-lab-cli measure --plot FILE`: magnitude and phase of the achieved admittance (DFT of
// the simulated record), the target 1/(Mt s² + Dt s + Kt) and the fitted 1/(M̂ s² + D̂ s + K̂), with
// M̂, D̂, K̂ next to Mt, Dt, Kt. A widget the GUI's measure dialog can show as it is. Needs a
// QApplication (the offscreen platform will do).
#pragma once

#include <QSize>
#include <QString>
#include <QWidget>

#include "implab/impedance_measurement.h"

namespace implab::ui {

class BodePlot : public QWidget {
 public:
  explicit BodePlot(const ImpedanceMeasurement& m, QWidget* parent = nullptr);
};

// PNG or SVG by the path's ending; throws std::runtime_error when it cannot be written.
void writeBodeFigure(const QString& path, const ImpedanceMeasurement& m, QSize size = {1200, 900});

}  // namespace implab::ui
