#pragma once
// Runs work on Qt's thread pool and hands its result (or its error) back on the thread of
// `owner`, the way every job of the editor does: the GUI thread never waits. BackgroundJob is
// the state such a job keeps.
#include <QFuture>
#include <QMetaObject>
#include <QObject>
#include <QString>
#include <QtConcurrent/QtConcurrentRun>
#include <atomic>
#include <exception>
#include <functional>
#include <memory>

#include "core/base/error.h"

namespace mg::editor {

/// `done(result, error)` runs on the owner's thread: result set on success, error set (the
/// exception's message, or `cancelled` for mg::Cancelled) otherwise.
template <typename T>
QFuture<void> run_in_background(QObject* owner, std::function<std::shared_ptr<const T>()> work,
                                const QString& cancelled, std::function<void(std::shared_ptr<const T>, QString)> done) {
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
    QMetaObject::invokeMethod(
        owner, [result, error, done]() { done(result, error); }, Qt::QueuedConnection);
  });
}

/// What a cancellable job of the editor keeps: one run at a time, a flag its work polls to
/// stop, and a destructor that cancels the run and waits for it. Subclasses declare their
/// signals and start through launch().
class BackgroundJob : public QObject {
 public:
  using QObject::QObject;
  ~BackgroundJob() override {
    cancel_ = true;
    future_.waitForFinished();
  }
  void cancel() { cancel_ = true; }
  bool running() const { return running_; }

 protected:
  bool cancelled() const { return cancel_; }  ///< for the work, on the worker thread
  /// Runs `work` (see run_in_background) unless a run is going; `done` runs on this object's
  /// thread once it is over.
  template <typename T>
  void launch(std::function<std::shared_ptr<const T>()> work, QString cancelled_message,
              std::function<void(std::shared_ptr<const T>, QString)> done) {
    if (running_) return;
    running_ = true;
    cancel_ = false;
    future_ = run_in_background<T>(this, std::move(work), std::move(cancelled_message),
                                   [this, done = std::move(done)](std::shared_ptr<const T> result, QString error) {
                                     running_ = false;
                                     done(std::move(result), std::move(error));
                                   });
  }

 private:
  std::atomic<bool> cancel_{false};
  bool running_ = false;
  QFuture<void> future_;
};

}  // namespace mg::editor
