#include "editor/controllers/labels_controller.h"

#include <QCompleter>
#include <QDialog>
#include <QDialogButtonBox>
#include <QLabel>
#include <QLineEdit>
#include <QVBoxLayout>

#include "core/base/index.h"
#include "core/base/text.h"
#include "editor/document/document.h"
#include "editor/views/label_track.h"

namespace mg::editor {

LabelsController::LabelsController(Document* doc, QWidget* view_parent)
    : QObject(view_parent), doc_(doc), track_(new LabelTrack(view_parent)) {
  connect(track_, &LabelTrack::create_requested, this, &LabelsController::create);
  connect(track_, &LabelTrack::change_requested, this, &LabelsController::change);
  connect(track_, &LabelTrack::rename_requested, this, &LabelsController::rename);
  connect(track_, &LabelTrack::delete_requested, this, &LabelsController::remove);
  connect(track_, &LabelTrack::frame_clicked, this, &LabelsController::frame_requested);
  connect(doc_, &Document::labels_changed, this, [this](int t) {
    if (t == take_) track_->set_labels(doc_->project().takes[ix(t)].labels);
  });
  connect(doc_, &Document::project_opened, this, [this]() { show_take(-1, 0); });
  connect(doc_, &Document::takes_changed, this, [this]() {
    if (take_ >= static_cast<int>(doc_->project().takes.size())) show_take(-1, 0);  // its import undone
  });
}

void LabelsController::show_take(int take, int frames, const std::vector<Label>& labels) {
  const bool in_project = take >= 0 && take < static_cast<int>(doc_->project().takes.size());
  take_ = in_project ? take : -1;
  track_->set_take(frames, in_project ? doc_->project().takes[ix(take)].labels : labels, in_project);
}

QString LabelsController::ask_name(const QString& title, const QString& current) {
  const QStringList names = doc_->label_names();
  if (prompt_) return prompt_(title, names, current).trimmed();
  QDialog dialog(track_->window());
  dialog.setWindowTitle(title);
  auto* layout = new QVBoxLayout(&dialog);
  layout->addWidget(new QLabel(
      names.isEmpty() ? tr("Action name:") : tr("Action name (the project's names complete as you type):"), &dialog));
  auto* edit = new QLineEdit(current, &dialog);
  auto* completer = new QCompleter(names, edit);
  completer->setCaseSensitivity(Qt::CaseInsensitive);
  completer->setFilterMode(Qt::MatchContains);
  edit->setCompleter(completer);
  edit->selectAll();
  layout->addWidget(edit);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  layout->addWidget(buttons);
  dialog.resize(360, dialog.sizeHint().height());
  if (dialog.exec() != QDialog::Accepted) return {};
  return edit->text().trimmed();
}

bool LabelsController::apply(std::vector<Label> labels, const QString& text) {
  QString error;
  if (doc_->set_labels(take_, std::move(labels), text, &error)) return true;
  emit message(tr("Labels: %1").arg(error));
  return false;
}

bool LabelsController::create(int begin, int end) {
  if (take_ < 0) return false;
  const QString name = ask_name(tr("New label, frames %1 to %2").arg(begin).arg(end - 1), {});
  if (name.isEmpty()) {
    emit message(tr("No label made (no name given)"));
    return false;
  }
  std::vector<Label> labels = doc_->project().takes[ix(take_)].labels;
  labels.push_back({name.toStdString(), begin, end});
  if (!apply(std::move(labels), tr("Add label %1").arg(name))) return false;
  emit message(tr("Labelled frames %1 to %2 of %3 as %4")
                   .arg(begin)
                   .arg(end - 1)
                   .arg(QString::fromStdString(doc_->project().takes[ix(take_)].name), name));
  return true;
}

bool LabelsController::change(int index, int begin, int end) {
  if (take_ < 0) return false;
  std::vector<Label> labels = doc_->project().takes[ix(take_)].labels;
  if (index < 0 || index >= static_cast<int>(labels.size())) return false;
  Label& l = labels[ix(index)];
  const bool moved = end - begin == l.end - l.begin;
  const QString name = QString::fromStdString(l.name);
  l.begin = begin;
  l.end = end;
  return apply(std::move(labels), moved ? tr("Move label %1").arg(name) : tr("Resize label %1").arg(name));
}

bool LabelsController::rename(int index) {
  if (take_ < 0) return false;
  std::vector<Label> labels = doc_->project().takes[ix(take_)].labels;
  if (index < 0 || index >= static_cast<int>(labels.size())) return false;
  const QString old = QString::fromStdString(labels[ix(index)].name);
  const QString name = ask_name(tr("Rename label %1").arg(old), old);
  if (name.isEmpty() || name == old) return false;
  labels[ix(index)].name = name.toStdString();
  return apply(std::move(labels), tr("Rename label %1 to %2").arg(old, name));
}

bool LabelsController::remove(int index) {
  if (take_ < 0) return false;
  std::vector<Label> labels = doc_->project().takes[ix(take_)].labels;
  if (index < 0 || index >= static_cast<int>(labels.size())) return false;
  const QString name = QString::fromStdString(labels[ix(index)].name);
  labels.erase(labels.begin() + index);
  if (!apply(std::move(labels), tr("Delete label %1").arg(name))) return false;
  emit message(tr("Deleted label %1 (Edit > Undo brings it back)").arg(name));
  return true;
}

}  // namespace mg::editor
