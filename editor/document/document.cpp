#include "editor/document/document.h"

#include <QUndoCommand>

#include "core/base/error.h"
#include "core/database/take_sync.h"

namespace mg::editor {
namespace {

class SetSyncCommand : public QUndoCommand {
 public:
  SetSyncCommand(Document* doc, int take, int sensor, SensorSync before, SensorSync after)
      : doc_(doc), take_(take), sensor_(sensor), before_(before), after_(after) {
    setText(QObject::tr("Change sync offset"));
  }
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = dynamic_cast<const SetSyncCommand*>(other);
    if (!o || o->take_ != take_ || o->sensor_ != sensor_) return false;
    after_ = o->after_;
    return true;
  }
  void redo() override { doc_->apply_sync(take_, sensor_, after_); }
  void undo() override { doc_->apply_sync(take_, sensor_, before_); }

 private:
  Document* doc_;
  int take_, sensor_;
  SensorSync before_, after_;
};

}  // namespace

Document::Document(QObject* parent) : QObject(parent) {}

bool Document::open(const QString& path, QString* error) {
  try {
    Project p = load_project(path.toStdString());
    project_ = std::move(p);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  open_ = true;
  takes_.clear();
  virtual_.clear();
  undo_.clear();
  emit project_opened();
  return true;
}

bool Document::save(QString* error) {
  try {
    save_project(project_, project_.path);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  undo_.setClean();
  return true;
}

std::shared_ptr<const Take> Document::take(int index) {
  if (index < 0 || index >= static_cast<int>(project_.takes.size())) return nullptr;
  auto& slot = takes_[index];
  if (!slot) slot = std::make_shared<const Take>(load_take(project_.takes[static_cast<std::size_t>(index)]));
  return slot;
}

std::shared_ptr<const SensorStream> Document::virtual_sensor(int take_index, int sensor) {
  auto& slot = virtual_[{take_index, sensor}];
  if (!slot) {
    const auto t = take(take_index);
    const auto& entry = project_.takes[static_cast<std::size_t>(take_index)];
    if (!t || sensor < 0 || sensor >= static_cast<int>(entry.sensors.size())) return nullptr;
    slot = std::make_shared<const SensorStream>(mg::virtual_sensor(*t, entry.sensors[static_cast<std::size_t>(sensor)].site));
  }
  return slot;
}

void Document::set_sync_offset(int take_index, int sensor, double offset_s) {
  const SensorSync before = project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).sync;
  SensorSync after = before;
  after.source = SensorSync::Source::manual;
  after.offset_s = offset_s;
  undo_.push(new SetSyncCommand(this, take_index, sensor, before, after));
}

void Document::apply_sync(int take_index, int sensor, const SensorSync& sync) {
  project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).sync = sync;
  emit sync_changed(take_index, sensor);
}

std::string Document::serialised() const {
  const auto base = project_.path.has_parent_path() ? project_.path.parent_path() : std::filesystem::path(".");
  return project_to_json(project_, std::filesystem::absolute(base));
}

}  // namespace mg::editor
