#include "editor/jobs/sync_job.h"

#include "core/base/index.h"

namespace mg::editor {

void SyncJob::start(const Project& project, std::vector<int> takes) {
  Project part;
  part.path = project.path;
  part.database = project.database;
  for (const int t : takes) part.takes.push_back(project.takes.at(ix(t)));
  launch<SyncRun>(
      [this, part = std::move(part), takes = std::move(takes)]() mutable {
        auto run = std::make_shared<SyncRun>();
        run->reports = synchronise_project(part, {}, false, 0, [this](std::size_t done, std::size_t total) {
          QMetaObject::invokeMethod(
              this, [this, done, total]() { emit progress(static_cast<int>(done), static_cast<int>(total)); },
              Qt::QueuedConnection);
          return !BackgroundJob::cancelled();
        });
        if (BackgroundJob::cancelled()) throw Cancelled();
        run->takes = std::move(takes);
        run->entries = std::move(part.takes);
        return std::shared_ptr<const SyncRun>(std::move(run));
      },
      tr("Synchronisation cancelled"),
      [this](const std::shared_ptr<const SyncRun>& run, const QString& error) {
        if (run)
          emit finished(run);
        else if (BackgroundJob::cancelled())
          emit cancelled();
        else
          emit failed(error);
      });
}

QString sync_summary(const SyncRun& run) {
  int estimated = 0, manual = 0, unsure = 0, failed = 0;
  for (const auto& r : run.reports) {
    if (!r.error.empty())
      ++failed;
    else if (r.kept_manual)
      ++manual;
    else if (r.low_confidence)
      ++unsure;
    else
      ++estimated;
  }
  const auto count = [](int n, const char* one, const char* many) {
    return QStringLiteral("%1 %2").arg(n).arg(QString::fromLatin1(n == 1 ? one : many));
  };
  QString text =
      QObject::tr("Synchronised %1 of %2")
          .arg(count(estimated, "sensor", "sensors"), count(static_cast<int>(run.takes.size()), "take", "takes"));
  if (manual > 0) text += QObject::tr("; %1 kept").arg(count(manual, "manual offset", "manual offsets"));
  if (unsure > 0) text += QObject::tr("; %1 unsure (the session's offset used, flagged)").arg(unsure);
  if (failed > 0) text += QObject::tr("; %1 failed").arg(failed);
  return text;
}

}  // namespace mg::editor
