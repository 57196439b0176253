#pragma once
// The open project and its undo history. Views read the project through the document and change
// it only through commands pushed on the undo stack; every command emits a typed change signal.
#include <QObject>
#include <QString>
#include <QUndoStack>
#include <map>
#include <memory>

#include "core/database/project.h"
#include "core/sensors/sensor_stream.h"

namespace mg::editor {

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);

  /// Reads a project file; on failure returns false with the reader's message and keeps the
  /// project that was open.
  bool open(const QString& path, QString* error);
  /// Saves atomically to the file it came from.
  bool save(QString* error);
  bool is_open() const { return open_; }

  const Project& project() const { return project_; }
  QUndoStack* undo_stack() { return &undo_; }
  /// The take with its sensors, imported on first use and kept.
  std::shared_ptr<const Take> take(int index);
  /// The virtual accelerometer at a sensor's site (computed on first use and kept).
  std::shared_ptr<const SensorStream> virtual_sensor(int take, int sensor);

  /// Pushes an undoable change of a sensor's offset (source becomes manual). Consecutive
  /// changes of the same sensor (a drag) merge into one undo step.
  void set_sync_offset(int take, int sensor, double offset_s);

  /// The project as it would be saved: what undo tests compare.
  std::string serialised() const;

  /// Used by commands only.
  void apply_sync(int take, int sensor, const SensorSync& sync);

 signals:
  void project_opened();
  void sync_changed(int take, int sensor);

 private:
  Project project_;
  bool open_ = false;
  QUndoStack undo_;
  std::map<int, std::shared_ptr<const Take>> takes_;
  std::map<std::pair<int, int>, std::shared_ptr<const SensorStream>> virtual_;
};

}  // namespace mg::editor
