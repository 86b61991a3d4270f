// Which columns of a reference CSV hold time, x, y, fx and fy, when its header names are not the
// ones core reads by itself (t/time, x, y, fx, fy): a combo of the file's columns (or "none") per
// quantity, guessed from the names ("time_s" → time, "ee_x" → x, "force_y" → fy), and a preview of
// the first rows. OK is refused, with the reason shown, while no time column or no data column is
// chosen. The result is a core ReferenceColumnMap (reference_curve.h).
#pragma once

#include <QDialog>
#include <QStringList>
#include <array>

#include "implab/reference_curve.h"

class QComboBox;
class QLabel;

namespace implab::ui {

class ReferenceMappingDialog : public QDialog {
  Q_OBJECT
 public:
  // Roles, in the order of the combos: time, then x, y, fx, fy (RefQuantity + 1).
  static constexpr int kRoles = 1 + kRefQuantities;

  // columns: the file's header names; text: the file (its first rows are previewed).
  ReferenceMappingDialog(const QString& file, const QStringList& columns, const QString& text,
                         QWidget* parent = nullptr);

  // The column chosen for a role, or an empty string for "none".
  QString column(int role) const;
  void setColumn(int role, const QString& name);  // "" = none
  QComboBox* combo(int role) const { return combos_[role]; }
  QString message() const;  // why OK was refused, empty when it was not
  ReferenceColumnMap map() const;

  // The guess for a header name: the role it looks like, or −1.
  static int guessRole(const QString& name);

  void accept() override;

 private:
  std::array<QComboBox*, kRoles> combos_{};
  QLabel* message_ = nullptr;
};

}  // namespace implab::ui
