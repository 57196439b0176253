#pragma once
// Imports takes into the open project on a worker (a BackgroundJob): plans the files and
// folders given (core/database/session_import.h: formats by content, sensors paired with motion
// files by name), then reads each planned take in full, reporting each file as it goes. A take
// that fails to read is listed with its error and the others still import; cancel() stops at
// the next take and nothing of the run is kept.
#include <QObject>
#include <QString>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "core/database/project.h"
#include "core/database/session_import.h"
#include "editor/jobs/background.h"

namespace mg::editor {

/// What an import run leaves for the document (the takes read) and for the user (what was not).
struct ImportResult {
  std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>> takes;  ///< in plan order
  std::vector<SkippedFile> failed;  ///< planned takes that did not read, with the reader's message
  ImportPlan plan;                  ///< the unpaired sensors and the files skipped are listed from it
};

class ImportJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;
  /// Starts importing `paths` into (a copy of) `project`. Ignored while running.
  void start(std::vector<std::filesystem::path> paths, const Project& project);

 signals:
  /// Before take `done` + 1 of `total` is read (`file` its motion file); done == total at the end.
  void progress(int done, int total, const QString& file);
  void finished(std::shared_ptr<const mg::editor::ImportResult> result);
  /// The import could not even be planned (more files than any session has).
  void failed(const QString& message);
  void cancelled();
};

/// The lines that tell the user what an import did not bring in ("a99.accel.csv: no motion
/// file of its name (attach it to a take by hand)"), empty when everything imported.
QStringList import_report(const ImportResult& result);

}  // namespace mg::editor
