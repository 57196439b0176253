#pragma once
// Runs work on Qt's thread pool and hands its result (or its error) back on the thread of
// `owner`, the way every job of the editor does: the GUI thread never waits.
#include <QFuture>
#include <QMetaObject>
#include <QObject>
#include <QString>
#include <QtConcurrent/QtConcurrentRun>
#include <exception>
#include <functional>
#include <memory>

#include "core/base/error.h"

namespace mg::editor {

/// `done(result, error)` runs on the owner's thread: result set on success, error set (the
/// exception's message, or `cancelled` for mg::Cancelled) otherwise.
template <typename T>
QFuture<void> run_in_background(QObject* owner, std::function<std::shared_ptr<const T>()> work, QString cancelled,
                                std::function<void(std::shared_ptr<const T>, QString)> done) {
  return QtConcurrent::run([owner, work = std::move(work), cancelled, done = std::move(done)]() {
    std::shared_ptr<const T> result;
    QString error;
    try {
      result = work();
    } catch (const Cancelled&) {
      error = cancelled;
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
    QMetaObject::invokeMethod(owner, [result, error, done]() { done(result, error); }, Qt::QueuedConnection);
  });
}

}  // namespace mg::editor
