// File ▸ Export video…: the run from t = 0 to now (or a chosen range of it) as an MP4 (H.264),
// WebM (VP9) or GIF, rendered offline by replaying the run headless with its own Simulator
// (recordReplay), with a progress dialog and Cancel. The live run goes on untouched: it is neither
// paused nor read while the replay renders. A cancelled export leaves no file and no temporary.
#pragma once

#include <QDialog>

#include "implab/video.h"
#include "video_recorder.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace implab::ui {

class VideoExportDialog : public QDialog {
  Q_OBJECT
 public:
  // t_now: the live run's time [s], the end of the range by default.
  VideoExportDialog(const Replay& replay, double t_now, QWidget* parent = nullptr);

  void setPath(const QString& path);
  // The scenario file the program opened or saved: Export refuses to replace it.
  void setKeep(const QString& scenario_file) { keep_ = scenario_file; }
  void setFps(int fps);
  void setFrameSize(QSize size);
  void setVideoLayout(VideoLayout layout);
  void setRange(double t0, double t1);
  VideoSettings settings() const;
  double rangeStart() const;
  double rangeEnd() const;

  // Checks the settings, then renders with a progress dialog. True when the file was written;
  // false when cancelled (cancelled() is then true) or refused or failed (the reason: error()).
  bool exportVideo();
  bool cancelled() const { return cancelled_; }
  QString error() const { return error_; }
  double lastSeconds() const { return last_seconds_; }  // [s] the last export took

 protected:
  // Export: asks before replacing an existing file (confirmExport, as File ▸ Export), renders,
  // and closes only when the file was written.
  void accept() override;

 private:
  void browse();
  // settings() with the format its file name gives, checked (a range that is not empty, a frame
  // rate that divides the step rate, ...); throws ScenarioError naming what is wrong.
  VideoSettings checkedSettings() const;
  void updateSummary();

  Replay replay_;
  double t_now_;
  QString keep_;
  QLineEdit* path_;
  QSpinBox *fps_, *width_, *height_;
  QComboBox* layout_;
  QDoubleSpinBox *from_, *to_;
  QLabel *summary_, *message_;
  bool cancelled_ = false;
  QString error_;
  double last_seconds_ = 0.0;
};

}  // namespace implab::ui
