#pragma once
// The transition inspector's controller: fills the inspector from the document's graph, has
// every transition measured on a worker when the graph's database is ready (again only when a
// graph edit changes a transition's cuts), plays the transition selected as the Synthesizer
// plays it (handed to the window to loop in the viewport), and turns accept, reject, clear and
// notes into the document's undoable reviews.
#include <QObject>
#include <functional>
#include <memory>

#include "core/review/transition_quality.h"
#include "core/runtime/synthesizer.h"

class QWidget;

namespace mg::editor {

class Document;
class MeasureJob;
struct TransitionMeasures;
class TransitionInspector;

class ReviewController : public QObject {
  Q_OBJECT
 public:
  ReviewController(Document* doc, QWidget* view_parent);
  TransitionInspector* inspector() const { return inspector_; }
  MeasureJob* job() const { return job_; }
  /// The transition played last (null before one is).
  std::shared_ptr<const PlayedTransition> played() const { return played_; }
  /// The skeleton the transitions are played on (null before the first is).
  const Skeleton* skeleton() const { return synth_ ? &synth_->skeleton() : nullptr; }
  /// The measures of the document's graph as they are known (false: none yet, or of another
  /// graph's transitions), per edge.
  bool current_measures(std::vector<TransitionQuality>* quality, std::vector<bool>* measured) const;
  /// Plays transition `edge` (emits play); false with a message when there is no database yet.
  bool play(int edge);
  /// The review edits; false with a message when they do not apply.
  bool accept(int edge);
  bool reject(int edge);
  bool clear(int edge);
  bool set_note(int edge, const QString& note);
  /// Writes the review report (core review_html: the worst transitions with strips of stills
  /// rendered off screen) to `html_path` and the table beside it (same name, .csv). Needs the
  /// measures; refuses to write over the project, the graph or a take. `progress(done, total)`,
  /// called per transition pictured, may return false to cancel (nothing is written). False
  /// with `error` set when nothing was written.
  bool export_review(const QString& html_path, QString* error, const std::function<bool(int, int)>& progress = {});

 signals:
  /// Transition `edge` played: the window loops `played` at `speed` (a skeleton of the database).
  void play_requested(int edge, std::shared_ptr<const mg::PlayedTransition> played, double speed);
  void speed_changed(double speed);
  void measured();
  void message(const QString& text);

 private:
  void refill();
  void measure_if_needed();
  bool mark(int edge, std::optional<TransitionReview::Mark> mark, const std::string& note);

  Document* doc_;
  TransitionInspector* inspector_;
  MeasureJob* job_;
  std::shared_ptr<const TransitionMeasures> measures_;
  std::shared_ptr<const Database> synth_db_;  ///< the database synth_ was made for
  std::unique_ptr<Synthesizer> synth_;
  std::shared_ptr<const PlayedTransition> played_;
};

}  // namespace mg::editor
