// A layout that places its items left to right and wraps onto a new row when the width runs out
// (Qt has none of its own): the plot panel's strip of kept-run check boxes, which must not widen
// the window however many runs are kept. Rows are as tall as their tallest item; the layout's
// height follows its width (heightForWidth), so the parent grows a row at a time.
#pragma once

#include <QLayout>
#include <QList>

namespace implab::ui {

class FlowLayout : public QLayout {
 public:
  explicit FlowLayout(QWidget* parent = nullptr, int spacing = 6);
  ~FlowLayout() override;

  void addItem(QLayoutItem* item) override;
  int count() const override { return int(items_.size()); }
  QLayoutItem* itemAt(int index) const override;
  QLayoutItem* takeAt(int index) override;
  Qt::Orientations expandingDirections() const override { return {}; }
  bool hasHeightForWidth() const override { return true; }
  int heightForWidth(int width) const override;
  QSize minimumSize() const override;     // the widest item: any narrower width wraps
  QSize sizeHint() const override;        // one row, or rows of kHintWidth when longer
  static constexpr int kHintWidth = 480;  // [px]
  void setGeometry(const QRect& rect) override;

 private:
  // Lays the items out in rect (or only measures, when apply is false); returns the height used.
  int place(const QRect& rect, bool apply) const;

  QList<QLayoutItem*> items_;
  int spacing_;
};

}  // namespace implab::ui
