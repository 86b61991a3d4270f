// A parameter's unit as the widgets write it: the core's ASCII units (for terminals and CSV
// headers, e.g. "N*s/m", "1/s^2") with the middle dot and superscripts the sidebar uses.
#pragma once

#include <QString>

namespace implab::ui {

inline QString displayUnit(const char* ascii) {
  QString u = QString::fromUtf8(ascii);
  u.replace(QLatin1Char('*'), QChar(0x00B7));              // N·s/m
  u.replace(QLatin1String("^2"), QString(QChar(0x00B2)));  // 1/s²
  return u;
}

}  // namespace implab::ui
