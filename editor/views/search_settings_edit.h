#pragma once
// The search mode and its settings as the Playback and Evaluation docks offer them: a mode box
// (match, paper) and the settings as `mgtool --set` takes them, KEY=VALUE pairs separated by
// spaces or semicolons ("start_after_s=0.6 margin=0.7"), the mode's keys in the tooltip.
#include <QLineEdit>

#include "core/runtime/local_search.h"

class QComboBox;
class QFormLayout;

namespace mg::editor {

class SearchSettingsEdit : public QLineEdit {
  Q_OBJECT
 public:
  /// Adds the rows "Search" (the mode box) and "Settings" (this field) to `form`.
  SearchSettingsEdit(QFormLayout* form, QWidget* parent);
  QComboBox* mode_box() const { return mode_; }
  QString mode() const;
  /// The settings for the chosen mode, checked (names and values); false with a message
  /// naming the bad setting otherwise.
  bool settings(SearchSettings* out, QString* error) const;

 private:
  void follow_mode();  ///< lists the mode's keys in the tooltip
  QComboBox* mode_;
};

}  // namespace mg::editor
