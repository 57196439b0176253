#pragma once
// Imports a file on a worker thread so that the window stays responsive; reports the take or
// the reader's one-line error back on the GUI thread.
#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <memory>

#include "core/database/import.h"

namespace mg::editor {

class LoadTakeJob : public QObject {
  Q_OBJECT
 public:
  explicit LoadTakeJob(QObject* parent = nullptr);
  /// Starts loading; a job already running is left to finish but its result is dropped.
  void start(const QString& path, const ImportOptions& options = {});

 signals:
  void loaded(std::shared_ptr<const mg::Take> take, const QString& path);
  void failed(const QString& message, const QString& path);

 private:
  struct Result {
    std::shared_ptr<const Take> take;
    QString error;
  };
  QFutureWatcher<Result>* watcher_ = nullptr;
  quint64 generation_ = 0;
};

}  // namespace mg::editor
