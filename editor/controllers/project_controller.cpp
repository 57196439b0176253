#include "editor/controllers/project_controller.h"

#include <QAction>
#include <QFileDialog>
#include <QMessageBox>
#include <QProgressDialog>

#include "editor/document/document.h"
#include "editor/jobs/import_job.h"

namespace mg::editor {

ProjectController::ProjectController(Document* doc, QWidget* window,
                                     std::function<bool(const QString&)> confirm_discard)
    : QObject(window),
      doc_(doc),
      window_(window),
      confirm_discard_(std::move(confirm_discard)),
      new_project_(new QAction(tr("&New project..."), this)),
      import_files_(new QAction(tr("&Import takes..."), this)),
      import_folder_(new QAction(tr("Import &folder..."), this)),
      job_(new ImportJob(this)) {
  new_project_->setShortcut(QKeySequence::New);
  new_project_->setStatusTip(tr("Start an empty project; then import takes into it"));
  import_files_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_I));
  import_files_->setStatusTip(tr("Add motion files (BVH, ASF/AMC, C3D, Nexus CSV) and their accelerometer CSVs"));
  import_folder_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_I));
  import_folder_->setStatusTip(tr("Add every take of a folder (a Vicon session), sensors paired by name"));
  const auto update = [this]() {
    import_files_->setEnabled(doc_->is_open() && !job_->running());
    import_folder_->setEnabled(doc_->is_open() && !job_->running());
  };
  update();
  connect(doc_, &Document::project_opened, this, update);
  connect(new_project_, &QAction::triggered, this, &ProjectController::choose_new);
  connect(import_files_, &QAction::triggered, this, &ProjectController::choose_files);
  connect(import_folder_, &QAction::triggered, this, &ProjectController::choose_folder);

  connect(job_, &ImportJob::progress, this, [this](int done, int total, const QString& file) {
    if (!progress_) return;
    progress_->setMaximum(std::max(total, 1));
    progress_->setValue(done);
    progress_->setLabelText(done < total ? tr("Reading %1 (%2 of %3)").arg(file).arg(done + 1).arg(total)
                                         : tr("Adding the takes"));
  });
  const auto ended = [this, update]() {
    if (progress_) progress_->deleteLater();
    progress_ = nullptr;
    update();
  };
  connect(job_, &ImportJob::finished, this, [this, ended](const std::shared_ptr<const ImportResult>& r) {
    ended();
    on_finished(*r);
  });
  connect(job_, &ImportJob::failed, this, [this, ended](const QString& m) {
    ended();
    report_ = {m};
    emit message(tr("Import failed: %1").arg(m));
    if (dialogs_) QMessageBox::warning(window_, tr("Import takes"), m);
    emit import_ended(m);
  });
  connect(job_, &ImportJob::cancelled, this, [this, ended]() {
    ended();
    report_.clear();
    emit message(tr("Import cancelled: nothing was added"));
    emit import_ended(tr("cancelled"));
  });
}

bool ProjectController::new_project(const QString& path) {
  if (doc_->is_open() && confirm_discard_ && !confirm_discard_(tr("start a new project"))) return false;
  QString error;
  if (!doc_->create(path, &error)) {
    emit message(tr("New project: %1").arg(error));
    if (dialogs_) QMessageBox::warning(window_, tr("New project"), error);
    return false;
  }
  emit created(path);
  emit message(tr("New project %1: import takes into it (File > Import takes, or drop files here)").arg(path));
  return true;
}

bool ProjectController::import_paths(const QStringList& paths) {
  if (!doc_->is_open()) {
    emit message(tr("Open or start a project first (File > New project), then import takes into it"));
    return false;
  }
  if (job_->running()) {
    emit message(tr("An import is running: wait for it or cancel it"));
    return false;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& p : paths) files.emplace_back(p.toStdString());
  report_.clear();
  progress_ = new QProgressDialog(tr("Looking at the files"), tr("Cancel"), 0, 1, window_);
  progress_->setWindowTitle(tr("Import takes"));
  progress_->setMinimumDuration(300);  // a quick import shows no dialog
  progress_->setAutoClose(false);
  progress_->setAutoReset(false);
  connect(progress_, &QProgressDialog::canceled, job_, &ImportJob::cancel);
  job_->start(std::move(files), doc_->project());
  import_files_->setEnabled(false);
  import_folder_->setEnabled(false);
  emit message(tr("Importing..."));
  return true;
}

void ProjectController::on_finished(const ImportResult& r) {
  doc_->add_takes(r.takes);
  report_ = import_report(r);
  const int n = static_cast<int>(r.takes.size());
  emit message(report_.isEmpty()
                   ? tr("Imported %n take(s)", nullptr, n)
                   : tr("Imported %n take(s); %1 not imported (see the list)", nullptr, n).arg(report_.size()));
  if (dialogs_ && !report_.isEmpty()) {
    auto* box = new QMessageBox(QMessageBox::Information, tr("Import takes"),
                                tr("Imported %n take(s). Not imported:", nullptr, n), QMessageBox::Ok, window_);
    box->setDetailedText(report_.join(QLatin1Char('\n')));
    box->setInformativeText(report_.mid(0, 8).join(QLatin1Char('\n')) +
                            (report_.size() > 8 ? tr("\n... and %1 more").arg(report_.size() - 8) : QString()));
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
  emit imported(n);
}

void ProjectController::choose_new() {
  const QString path = QFileDialog::getSaveFileName(window_, tr("New project"), {}, tr("Projects (*.mgproj)"));
  if (path.isEmpty()) return;
  new_project(path.endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive) ? path : path + QStringLiteral(".mgproj"));
}

void ProjectController::choose_files() {
  const QStringList files = QFileDialog::getOpenFileNames(
      window_, tr("Import takes"), {}, tr("Takes and sensors (*.bvh *.amc *.asf *.c3d *.csv);;All files (*)"));
  if (!files.isEmpty()) import_paths(files);
}

void ProjectController::choose_folder() {
  const QString dir = QFileDialog::getExistingDirectory(window_, tr("Import a folder of takes"));
  if (!dir.isEmpty()) import_paths({dir});
}

}  // namespace mg::editor
