#pragma once
// The search mode's settings as the user types them, as `mgtool --set` takes them:
// KEY=VALUE pairs separated by spaces or semicolons ("margin=0.6 hold=20 fit=0.5"). Shared by
// the Playback and Evaluation docks; the keys of the chosen mode are in the tooltip.
#include <QLineEdit>

#include "core/runtime/local_search.h"

namespace mg::editor {

class SearchSettingsEdit : public QLineEdit {
  Q_OBJECT
 public:
  explicit SearchSettingsEdit(QWidget* parent = nullptr);
  /// Lists the mode's keys in the tooltip.
  void set_mode(const QString& mode);
  /// The settings for `mode`, checked (names and values); false with a message naming the bad
  /// setting otherwise.
  bool settings(const QString& mode, SearchSettings* out, QString* error) const;
};

}  // namespace mg::editor
