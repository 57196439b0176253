#include "editor/jobs/import_job.h"

namespace mg::editor {

void ImportJob::start(std::vector<std::filesystem::path> paths, const Project& project) {
  launch<ImportResult>(
      [this, paths = std::move(paths), project]() {
        auto result = std::make_shared<ImportResult>();
        result->plan = plan_import(paths, project);
        const int total = static_cast<int>(result->plan.items.size());
        for (int i = 0; i < total; ++i) {
          if (BackgroundJob::cancelled()) throw Cancelled();
          const ImportItem& item = result->plan.items[static_cast<std::size_t>(i)];
          const QString file = QString::fromStdString(item.motion.filename().string());
          QMetaObject::invokeMethod(
              this, [this, i, total, file]() { emit progress(i, total, file); }, Qt::QueuedConnection);
          try {
            auto [take, entry] = import_item(item);
            result->takes.emplace_back(std::make_shared<const Take>(std::move(take)), std::move(entry));
          } catch (const std::exception& e) {
            result->failed.push_back({item.motion, e.what()});
          }
        }
        QMetaObject::invokeMethod(
            this, [this, total]() { emit progress(total, total, QString()); }, Qt::QueuedConnection);
        return std::shared_ptr<const ImportResult>(std::move(result));
      },
      tr("Import cancelled"),
      [this](const std::shared_ptr<const ImportResult>& result, const QString& error) {
        if (result)
          emit finished(result);
        else if (BackgroundJob::cancelled())
          emit cancelled();
        else
          emit failed(error);
      });
}

QStringList import_report(const ImportResult& r) {
  QStringList lines;
  const auto name = [](const std::filesystem::path& p) { return QString::fromStdString(p.string()); };
  for (const auto& f : r.failed)
    lines << QObject::tr("%1: did not import: %2").arg(name(f.path), QString::fromStdString(f.why));
  for (const auto& s : r.plan.unpaired_sensors)
    lines << QObject::tr("%1: no motion file of its name took it (attach it to a take by hand)").arg(name(s));
  for (const auto& s : r.plan.skipped)
    lines << QObject::tr("%1: skipped: %2").arg(name(s.path), QString::fromStdString(s.why));
  return lines;
}

}  // namespace mg::editor
