#pragma once
// The main window: the 3-D viewport with the take, a play/pause control and a frame slider.
#include <QElapsedTimer>
#include <QMainWindow>
#include <QTimer>
#include <memory>

#include "core/database/take.h"

class QLabel;
class QSlider;
class QToolButton;

namespace mg::editor {

class LoadTakeJob;
class TakeScene;
class VtkViewport;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a take in the background; emits take_loaded or load_failed.
  void open_file(const QString& path);
  void set_frame(int frame);
  void set_playing(bool playing);
  bool playing() const { return timer_.isActive(); }
  /// Whether load errors also open a (non-blocking) message box; off for --screenshot runs.
  void set_error_dialogs(bool on) { error_dialogs_ = on; }

  VtkViewport* viewport() const { return viewport_; }
  TakeScene* scene() const { return scene_.get(); }
  const Take* take() const { return take_.get(); }
  QSlider* frame_slider() const { return slider_; }

 signals:
  void take_loaded();
  void load_failed(const QString& message);

 private:
  void on_loaded(std::shared_ptr<const Take> take, const QString& path);
  void on_tick();
  void update_frame_label();
  void choose_file();

  VtkViewport* viewport_ = nullptr;
  std::unique_ptr<TakeScene> scene_;
  std::shared_ptr<const Take> take_;
  LoadTakeJob* loader_ = nullptr;
  QToolButton* play_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* frame_label_ = nullptr;
  QTimer timer_;
  QElapsedTimer clock_;
  int play_start_frame_ = 0;
  bool error_dialogs_ = true;
};

}  // namespace mg::editor
