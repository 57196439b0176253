#pragma once
// The Playback dock's controller: it owns the panel and the playback job, plays a project
// take's sensors through the graph with the project's search settings (stored in the project
// when Play is pressed), and for the frame of the playback on screen shows its step in the
// panel, its walk in the graph view and why the search did what it did in the trace view.
#include <QObject>
#include <memory>
#include <vector>

#include "core/runtime/playback.h"
#include "core/runtime/search_trace.h"

class QWidget;

namespace mg::editor {

class Document;
class GraphView;
class PlaybackJob;
class PlaybackPanel;
class SearchTraceView;

class PlaybackController : public QObject {
  Q_OBJECT
 public:
  /// The panel is made with `view_parent` as its parent; `graph_view` shows the walk.
  PlaybackController(Document* doc, GraphView* graph_view, QWidget* view_parent);
  PlaybackPanel* panel() const { return panel_; }
  /// The rewind view of the last playback's search.
  SearchTraceView* trace_view() const { return trace_view_; }
  PlaybackJob* job() const { return job_; }
  /// The last playback, or null.
  const std::shared_ptr<const Playback>& playback() const { return playback_; }

  /// Plays project take `take` in the background; false with the reason in `why` when there is
  /// no graph with its database yet, the take does not exist or a playback is running.
  bool start(int take, const SearchSettings& settings, QString* why);
  /// Frame `frame` of the playback is on screen (-1: the playback is not shown): the panel
  /// names its clip, node, d_min and threshold, the graph view marks the walk.
  void show_frame(int frame);
  /// A playback to show (one of ours once computed, or a live or replayed session to rewind):
  /// kept as the last playback, its trace in the trace view; emits ready.
  void show_session(std::shared_ptr<const Playback> playback, const TraceSource& source);

 signals:
  /// A playback finished: the window shows its motion.
  void ready(std::shared_ptr<const mg::Playback> playback);
  void message(const QString& text);

 private:
  void fill_takes();

  Document* doc_;
  GraphView* graph_view_;
  PlaybackPanel* panel_;
  SearchTraceView* trace_view_;
  PlaybackJob* job_;
  TraceSource source_;  ///< what the playback running is of
  std::shared_ptr<const Playback> playback_;
  std::vector<int> edges_;  ///< clips of the walk in order
};

}  // namespace mg::editor
