#pragma once
// The label track's controller: it shows the labels of the project take on screen and turns
// what is dragged on the track into undoable edits of the project (create, move, resize,
// rename, delete). A new or renamed label is named in a small dialog that completes from the
// label names the project already has, so one action keeps one spelling.
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>
#include <vector>

#include "core/database/take.h"

class QWidget;

namespace mg::editor {

class Document;
class LabelTrack;

class LabelsController : public QObject {
  Q_OBJECT
 public:
  LabelsController(Document* doc, QWidget* view_parent);
  LabelTrack* track() const { return track_; }

  /// Shows the labels of project take `take` (of `frames` frames); -1 with a take that is in
  /// no project shows `labels` read-only, and frames 0 shows nothing.
  void show_take(int take, int frames, const std::vector<Label>& labels = {});
  int take() const { return take_; }

  /// Asks for a label's name: (dialog title, names to complete from, the name to start with);
  /// an empty answer cancels. Replaces the dialog (tests, scripted runs).
  using NamePrompt = std::function<QString(const QString&, const QStringList&, const QString&)>;
  void set_name_prompt(NamePrompt prompt) { prompt_ = std::move(prompt); }

  /// The edits the track proposes, also callable directly; false (with a message) when the
  /// edit does not apply or the user cancels the name.
  bool create(int begin, int end);
  bool change(int index, int begin, int end);
  bool rename(int index);
  bool remove(int index);

 signals:
  void message(const QString& text);
  void frame_requested(int frame);

 private:
  QString ask_name(const QString& title, const QString& current);
  bool apply(std::vector<Label> labels, const QString& text);

  Document* doc_;
  LabelTrack* track_;
  NamePrompt prompt_;
  int take_ = -1;
};

}  // namespace mg::editor
