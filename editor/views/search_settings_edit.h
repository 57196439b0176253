#pragma once
// The search mode and its settings as the Playback and Evaluation docks offer them: a mode box
// (match, paper) and the settings as `mgtool --set` takes them, KEY=VALUE pairs separated by
// spaces or semicolons ("start_after_s=0.6 margin=0.7"), read the same under every locale (the
// decimal point is '.'); the tooltip lists the mode's keys with their defaults and ranges.
#include <QLineEdit>

#include "core/runtime/search_settings.h"

class QComboBox;
class QFormLayout;

namespace mg::editor {

class SearchSettingsEdit : public QLineEdit {
  Q_OBJECT
 public:
  /// Adds the rows "Search" (the mode box) and "Settings" (this field) to `form`.
  SearchSettingsEdit(QFormLayout* form, QWidget* parent);
  QComboBox* mode_box() const { return mode_; }
  SearchMode mode() const;
  /// The chosen mode with the settings typed, checked (names, duplicates, ranges), over `base`
  /// (which gives the other mode's parameters and the fillers); false with a message naming the
  /// bad setting otherwise.
  bool settings(SearchSettings* out, QString* error, const SearchSettings& base = {}) const;
  /// Shows `settings`: its mode and the values that differ from the defaults.
  void set_settings(const SearchSettings& settings);

 private:
  void follow_mode();  ///< lists the mode's keys in the tooltip
  QComboBox* mode_;
};

}  // namespace mg::editor
