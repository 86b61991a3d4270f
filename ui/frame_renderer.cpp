#include "frame_renderer.h"

#include <QCoreApplication>
#include <QPainter>
#include <QWidget>
#include <QtCharts/QChartView>
#include <algorithm>
#include <cmath>

#include "arm_view.h"
#include "plot_panel.h"

namespace implab::ui {

namespace {
constexpr int kHeaderHeight = 46;      // [layout px]
constexpr double kSceneShare = 0.46;   // of the width, beside the plots
constexpr double kPlotPeriod = 1e-3;   // [s] between plot points, as SimRunner samples
constexpr double kTrailPeriod = 5e-3;  // [s] between trail points, as the main window adds
const QColor kBackground{"#fbfbf8"}, kRule{"#cfcfc6"}, kText{"#2d3436"}, kMuted{"#636e72"},
    kBar{"#2471a3"};

long everySteps(double period, double step) { return std::max(1L, std::lround(period / step)); }

QString gains(const Scenario& sc) {
  const auto& f = sc.impedance;
  QString s = f.enabled ? QStringLiteral("filter on: Mt %1 kg, Dt %2 N·s/m, Kt %3 N/m")
                              .arg(f.mt(0), 0, 'g', 4)
                              .arg(f.dt(0), 0, 'g', 4)
                              .arg(f.kt(0), 0, 'g', 4)
                        : QStringLiteral("impedance filter off");
  s += sc.wall.enabled ? QStringLiteral("   ·   wall Ke %1 N/m").arg(sc.wall.ke, 0, 'g', 4)
                       : QStringLiteral("   ·   no wall");
  return s;
}
}  // namespace

FrameRenderer::FrameRenderer(const Scenario& sc, QSize size, VideoLayout layout, double t0,
                             double t1)
    : sc_(sc), layout_(layout), t0_(t0), t1_(t1), image_(size, QImage::Format_RGB32) {
  scale_ = std::max(kMinScale, size.height() / kDesignHeight);
  const int w = int(std::lround(size.width() / scale_)),
            h = int(std::lround(size.height() / scale_));
  header_ = QRect(0, 0, w, kHeaderHeight);
  const int body = h - kHeaderHeight;
  const int scene_w = layout == VideoLayout::kScene ? w : int(std::lround(w * kSceneShare));
  scene_ = QRect(0, kHeaderHeight, scene_w, body);
  plots_ = QRect(scene_w + 1, kHeaderHeight + 2, w - scene_w - 3, body - 4);

  page_ = std::make_unique<QWidget>();
  page_->setAttribute(Qt::WA_DontShowOnScreen);
  page_->resize(w, h);
  arm_ = new ArmView(page_.get());
  arm_->setMinimumSize(0, 0);
  arm_->setGeometry(scene_);
  if (layout == VideoLayout::kScenePlots) {
    PlotPanel::Options opts;
    opts.controls = false;
    plot_panel_ = new PlotPanel(opts, page_.get());
    for (QChartView* v : plot_panel_->views()) v->setMinimumHeight(0);
    plot_panel_->setTimeRange(t0, std::max(t1, t0 + 1e-3));
    plot_panel_->setGeometry(plots_);
  }
  setScenario(sc);
  // Shown without a screen, so that layouts and resize events happen (the view fits the arm).
  page_->show();
  QCoreApplication::sendPostedEvents();
  plot_every_ = everySteps(kPlotPeriod, sc.sim.step);
  trail_every_ = everySteps(kTrailPeriod, sc.sim.step);
}

FrameRenderer::~FrameRenderer() = default;

void FrameRenderer::setScenario(const Scenario& sc) {
  sc_ = sc;
  arm_->setScenario(sc);
  if (plot_panel_) plot_panel_->setScenario(sc);
}

void FrameRenderer::add(const Snapshot& s) {
  last_ = s;
  if (plot_panel_ && s.step % plot_every_ == 0) pending_.push_back({s, false, {}});
  if (s.step % trail_every_ == 0) arm_->addTrail(s.pd, s.pr);
}

const QImage& FrameRenderer::render() {
  if (plot_panel_) {
    plot_panel_->append(pending_);  // renderTo below refreshes the charts and lays them out
    pending_.clear();
  }
  arm_->setFrame(last_, std::nullopt);

  image_.fill(kBackground);
  QPainter p(&image_);
  p.setRenderHints(QPainter::Antialiasing | QPainter::TextAntialiasing |
                   QPainter::SmoothPixmapTransform);
  p.scale(scale_, scale_);
  p.save();
  p.translate(scene_.topLeft());
  p.setClipRect(QRect(QPoint(0, 0), scene_.size()));
  arm_->paintScene(p, scale_);
  p.restore();
  if (plot_panel_) {
    p.setPen(QPen(kRule, 1));
    p.drawLine(QPointF(scene_.right() + 1, scene_.top()),
               QPointF(scene_.right() + 1, scene_.bottom()));
    plot_panel_->renderTo(&p, plots_);
  }
  drawHeader(p);
  return image_;
}

void FrameRenderer::drawHeader(QPainter& p) {
  p.fillRect(header_, kBackground);
  p.setPen(QPen(kRule, 1));
  p.drawLine(header_.bottomLeft(), header_.bottomRight());

  // The sim time, right-aligned, with its own progress bar across the video's range beneath.
  QFont big = page_->font();
  big.setPixelSize(22);
  big.setBold(true);
  p.setFont(big);
  p.setPen(kText);
  const QString time = QStringLiteral("t = %1 s").arg(last_.t, 0, 'f', 3);
  const int time_w = p.fontMetrics().horizontalAdvance(QStringLiteral("t = 0000.000 s"));
  const QRect time_box(header_.right() - time_w - 14, header_.top(), time_w, header_.height() - 6);
  p.drawText(time_box, Qt::AlignRight | Qt::AlignVCenter, time);
  const double span = std::max(t1_ - t0_, 1e-9);
  const double frac = std::clamp((last_.t - t0_) / span, 0.0, 1.0);
  const QRectF bar(header_.left(), header_.bottom() - 3, header_.width(), 3);
  p.fillRect(bar, QColor("#e4e4e0"));
  p.fillRect(QRectF(bar.left(), bar.top(), bar.width() * frac, bar.height()), kBar);

  // The scenario: name and plant on one line, the gains on the next.
  QFont name = page_->font();
  name.setPixelSize(15);
  name.setBold(true);
  p.setFont(name);
  const int left = 14;
  const int text_w = time_box.left() - left - 10;
  p.drawText(
      QRect(left, 4, text_w, 20), Qt::AlignLeft | Qt::AlignVCenter,
      QStringLiteral("%1   —   %2 plant")
          .arg(QString::fromStdString(sc_.name), QString::fromStdString(plantDescription(sc_))));
  QFont small = page_->font();
  small.setPixelSize(13);
  p.setFont(small);
  p.setPen(kMuted);
  p.drawText(QRect(left, 23, text_w, 18), Qt::AlignLeft | Qt::AlignVCenter, gains(sc_));
}

}  // namespace implab::ui
