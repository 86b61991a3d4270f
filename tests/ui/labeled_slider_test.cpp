// A parameter row's typed input: a number outside the row's range is kept as typed and refused on
// Enter, naming the value and the range, and the value stays what it was (Qt's own spin box drops
// the keystroke instead, so 50000 typed into a field whose maximum is 10000 applied 5000). A number
// inside the range applies on Enter, with no refusal.
#include "labeled_slider.h"

#include <gtest/gtest.h>

#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <QToolTip>
#include <cmath>

namespace implab::ui {
namespace {

struct Typed {
  QString text_after;      // the field's text after the keystrokes, before Enter
  QList<QString> refused;  // the reasons given
  QList<double> applied;   // the values emitted
  double value = 0.0;      // the row's value after Enter
};

Typed typeInto(LabeledSlider& row, const QString& text) {
  QSignalSpy refused(&row, &LabeledSlider::refused);
  QSignalSpy changed(&row, &LabeledSlider::valueChanged);
  QLineEdit* edit = row.field()->findChild<QLineEdit*>();
  row.field()->setFocus();
  edit->selectAll();
  QTest::keyClicks(edit, text);
  Typed t;
  t.text_after = edit->text();
  QTest::keyClick(row.field(), Qt::Key_Return);
  for (const QList<QVariant>& args : refused) t.refused << args.at(0).toString();
  for (const QList<QVariant>& args : changed) t.applied << args.at(0).toDouble();
  t.value = row.value();
  return t;
}

TEST(LabeledSlider, ATypedNumberAboveTheRangeIsRefusedAndChangesNothing) {
  LabeledSlider row("Kv", "1/s", 1.0, 1e4, /*log_scale=*/true, 1);
  row.setValue(2000.0);
  row.show();
  const Typed t = typeInto(row, "50000");
  EXPECT_EQ(t.text_after, "50000");  // kept as typed, not cut to 5000
  ASSERT_EQ(t.refused.size(), 1);
  EXPECT_EQ(t.refused.front(), "Kv = 50000 1/s is refused: allowed 1 to 10000 1/s");
  EXPECT_TRUE(t.applied.isEmpty());
  EXPECT_EQ(t.value, 2000.0);
  // Said at the field as well, for a panel whose message line is out of the eye's way.
  EXPECT_TRUE(QToolTip::isVisible());
  EXPECT_EQ(QToolTip::text(), t.refused.front());
}

TEST(LabeledSlider, ATypedNumberBelowTheRangeIsRefusedAndChangesNothing) {
  LabeledSlider row("Mt", "kg", 0.1, 100.0, /*log_scale=*/true, 3);
  row.setValue(1.0);
  row.show();
  const Typed t = typeInto(row, "0.01");
  ASSERT_EQ(t.refused.size(), 1);
  EXPECT_EQ(t.refused.front(), "Mt = 0.01 kg is refused: allowed 0.1 to 100 kg");
  EXPECT_TRUE(t.applied.isEmpty());
  EXPECT_EQ(t.value, 1.0);
}

TEST(LabeledSlider, ANumberInExponentFormIsTakenWhole) {
  // Qt's spin box dropped the 'e' of 1e9, so that 19 applied in silence.
  LabeledSlider row("Kt", "N/m", 0.1, 1e5, /*log_scale=*/true, 2);
  row.setValue(90.0);
  row.show();
  const Typed big = typeInto(row, "1e9");
  EXPECT_EQ(big.text_after, "1e9");
  ASSERT_EQ(big.refused.size(), 1);
  EXPECT_EQ(big.refused.front(), "Kt = 1e9 N/m is refused: allowed 0.1 to 100000 N/m");
  EXPECT_TRUE(big.applied.isEmpty());
  EXPECT_EQ(big.value, 90.0);
  const Typed ok = typeInto(row, "2.5e3");
  EXPECT_TRUE(ok.refused.isEmpty());
  ASSERT_EQ(ok.applied.size(), 1);
  EXPECT_EQ(ok.applied.front(), 2500.0);
}

TEST(LabeledSlider, TheFieldAcceptsTheModelsRangeBeyondTheSlidersSpan) {
  // The slider spans 0.1 to 1e5 N/m, the model allows 0 to 1e7: 1e6 is taken and shown as it is
  // (the slider at its end), and only what the model refuses is refused, naming its range.
  LabeledSlider row("Kt", "N/m", 0.1, 1e5, /*log_scale=*/true, 2);
  row.setAcceptedRange(0.0, 1e7);
  row.setValue(90.0);
  row.show();
  const Typed t = typeInto(row, "1000000");
  EXPECT_TRUE(t.refused.isEmpty());
  EXPECT_EQ(t.value, 1e6);
  EXPECT_EQ(row.slider()->value(), row.slider()->maximum());
  row.setValue(1e6);  // as the panel mirrors a value set elsewhere (a sweep cell): not clamped
  EXPECT_EQ(row.value(), 1e6);
  const Typed over = typeInto(row, "2e7");
  ASSERT_EQ(over.refused.size(), 1);
  EXPECT_EQ(over.refused.front(), "Kt = 2e7 N/m is refused: allowed 0 to 1e+07 N/m");
  EXPECT_EQ(over.value, 1e6);
}

TEST(LabeledSlider, ATypedNumberInsideTheRangeAppliesWithoutRefusal) {
  LabeledSlider row("Kv", "1/s", 1.0, 1e4, /*log_scale=*/true, 1);
  row.setValue(2000.0);
  row.show();
  const Typed t = typeInto(row, "3000");
  EXPECT_TRUE(t.refused.isEmpty());
  ASSERT_EQ(t.applied.size(), 1);
  EXPECT_EQ(t.applied.front(), 3000.0);
  EXPECT_EQ(t.value, 3000.0);
  // A refusal, then a good number: the good one applies and nothing more is refused.
  const Typed bad = typeInto(row, "20000");
  EXPECT_EQ(bad.refused.size(), 1);
  EXPECT_EQ(bad.value, 3000.0);
  const Typed good = typeInto(row, "4000");
  EXPECT_TRUE(good.refused.isEmpty());
  EXPECT_EQ(good.value, 4000.0);
}

// The field shows the value in force: in the row's decimals when they hold it to 0.05 %, else
// with more. A Kt of 0.004 N/m in a field of two decimals read "0.00" while the model ran with
// 0.004. Enter on a field left as shown keeps the value held, unrounded.
TEST(LabeledSlider, TheFieldShowsTheValueInForceNotARoundingOfIt) {
  LabeledSlider row("Kt", "N/m", 1.0, 1e4, /*log_scale=*/true, 2);
  row.setAcceptedRange(0.0, 1e7);
  row.show();
  QLineEdit* edit = row.field()->findChild<QLineEdit*>();
  row.setValue(90.0);
  EXPECT_EQ(edit->text(), "90.00");
  row.setValue(0.004);  // from code: a scenario file, an undo
  EXPECT_EQ(row.value(), 0.004);
  EXPECT_EQ(edit->text(), "0.004");
  const Typed t = typeInto(row, "0.0004");
  EXPECT_EQ(t.value, 0.0004);
  EXPECT_EQ(edit->text(), "0.0004");
  row.setValue(20000.0);
  EXPECT_EQ(edit->text(), "20000.00");
  // A critical Dt, 2·√(Mt·Kt) = 126.491106406735...: shown to the row's decimals (0.0004 % off),
  // held whole, and Enter on the unedited field changes nothing and emits nothing.
  const double critical = 2.0 * std::sqrt(2.0 * 2000.0);
  row.setValue(critical);
  EXPECT_EQ(edit->text(), "126.49");
  EXPECT_EQ(row.value(), critical);
  QSignalSpy edited(&row, &LabeledSlider::valueChanged);
  row.field()->setFocus();
  QTest::keyClick(row.field(), Qt::Key_Return);
  EXPECT_TRUE(edited.isEmpty());
  EXPECT_EQ(row.value(), critical);
  // The slider's values are the row's decimals, as before: two here.
  QSignalSpy changed(&row, &LabeledSlider::valueChanged);
  row.slider()->setValue(437);
  ASSERT_EQ(changed.size(), 1);
  const double v = changed.front().at(0).toDouble();
  EXPECT_EQ(v, std::round(v * 100.0) / 100.0) << v;
  EXPECT_EQ(edit->text(), QString::number(v, 'f', 2));
}

}  // namespace
}  // namespace implab::ui
