#pragma once
// Making a project in the editor: File > New project, Import takes (files, or a whole folder
// such as a Vicon session), and files dropped on the window. Imports run on a worker
// (ImportJob) with a progress dialog that can cancel; the takes read are added to the project
// in one undoable step, and what did not come in (a file that failed, a sensor that fits no
// motion file, a file that is no take) is listed to the user, not dropped.
#include <QObject>
#include <QString>
#include <QStringList>
#include <functional>

class QAction;
class QProgressDialog;
class QWidget;

namespace mg::editor {

class Document;
class ImportJob;
struct ImportResult;

class ProjectController : public QObject {
  Q_OBJECT
 public:
  /// `confirm_discard(what)`: true when the open project may be replaced (the window asks).
  ProjectController(Document* doc, QWidget* window, std::function<bool(const QString&)> confirm_discard);

  QAction* new_project_action() const { return new_project_; }
  QAction* import_files_action() const { return import_files_; }
  QAction* import_folder_action() const { return import_folder_; }

  /// Starts a new project at `path` (asking about unsaved changes first); false with a
  /// message when it cannot be written or the user keeps the open one.
  bool new_project(const QString& path);
  /// Imports files and folders into the open project on the worker; false (with a message)
  /// when no project is open or an import is running. imported() or import_ended() follows.
  bool import_paths(const QStringList& paths);
  ImportJob* job() const { return job_; }
  /// What the last import did not bring in (import_report), one line each.
  const QStringList& last_report() const { return report_; }
  /// Whether the report also opens a (non-blocking) message box; off in tests and screenshots.
  void set_dialogs(bool on) { dialogs_ = on; }

 signals:
  void message(const QString& text);
  /// A new project was started at `path` (it is open, empty).
  void created(const QString& path);
  /// An import added `takes` takes (0: none could be read).
  void imported(int takes);
  /// An import ended without adding anything: cancelled, or it could not be planned.
  void import_ended(const QString& why);

 private:
  void choose_new();
  void choose_files();
  void choose_folder();
  void on_finished(const ImportResult& result);

  Document* doc_;
  QWidget* window_;
  std::function<bool(const QString&)> confirm_discard_;
  QAction *new_project_, *import_files_, *import_folder_;
  ImportJob* job_;
  QProgressDialog* progress_ = nullptr;
  QStringList report_;
  bool dialogs_ = true;
};

}  // namespace mg::editor
