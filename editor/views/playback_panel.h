#pragma once
// Playback through the graph: choose a recorded sensor take of the project, a search mode and
// its settings,
// press Play; the avatar then moves through the graph in the viewport in real time and this
// panel shows, for the frame on screen, the clip, the node it leads to, d_min and the threshold.
#include <QWidget>

#include "core/runtime/search_settings.h"

class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;

namespace mg::editor {

class SearchSettingsEdit;

class PlaybackPanel : public QWidget {
  Q_OBJECT
 public:
  explicit PlaybackPanel(QWidget* parent = nullptr);
  /// Takes that can be played: their names and project indices.
  void set_takes(const QStringList& names, const std::vector<int>& indices);
  void set_ready(bool ready);  ///< a graph and its database are there
  /// Shows the project's search settings; what is typed is read over them (their fillers and
  /// the other mode's parameters are kept).
  void set_settings(const SearchSettings& settings);
  void set_busy(bool busy, double fraction = 0);
  /// What the frame on screen is in the walk.
  void show_step(const QString& text);
  QComboBox* takes() const { return takes_; }
  SearchSettingsEdit* settings_edit() const { return settings_; }
  QPushButton* play() const { return play_; }
  QString step_text() const;

 signals:
  /// Emitted with settings already checked for the mode.
  void play_requested(int take, const mg::SearchSettings& settings);
  void cancel_requested();

 private:
  QComboBox* takes_;
  SearchSettingsEdit* settings_;
  QPushButton* play_;
  QProgressBar* bar_;
  QLabel* step_;
  std::vector<int> indices_;
  SearchSettings base_;
  bool ready_ = false, busy_ = false;
};

}  // namespace mg::editor
