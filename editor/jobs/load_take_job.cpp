#include "editor/jobs/load_take_job.h"

#include <QtConcurrent/QtConcurrentRun>

#include "core/base/error.h"

namespace mg::editor {

LoadTakeJob::LoadTakeJob(QObject* parent) : QObject(parent) {}

void LoadTakeJob::start(const QString& path, const ImportOptions& options) {
  const quint64 gen = ++generation_;
  auto* watcher = new QFutureWatcher<Result>(this);
  connect(watcher, &QFutureWatcher<Result>::finished, this, [this, watcher, gen, path]() {
    const Result r = watcher->result();
    watcher->deleteLater();
    if (gen != generation_) return;  // superseded by a later start()
    if (r.take)
      emit loaded(r.take, path);
    else
      emit failed(r.error, path);
  });
  const std::string file = path.toStdString();
  watcher->setFuture(QtConcurrent::run([file, options]() -> Result {
    try {
      return {std::make_shared<const Take>(import_take(file, options)), {}};
    } catch (const std::exception& e) {
      return {nullptr, QString::fromUtf8(e.what())};
    }
  }));
}

}  // namespace mg::editor
