#include "editor/controllers/review_controller.h"

#include <QBuffer>
#include <QComboBox>
#include <QDateTime>
#include <QLineEdit>
#include <filesystem>
#include <map>

#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/output_guard.h"
#include "core/review/review_report.h"
#include "editor/document/document.h"
#include "editor/jobs/measure_job.h"
#include "editor/viewport/still_renderer.h"
#include "editor/views/transition_inspector.h"

namespace mg::editor {

namespace {
// Whether measures of graph `a` hold for graph `b`: the same transitions between the same cuts.
bool same_transitions(const MotionGraph& a, const MotionGraph& b) {
  if (a.edges.size() != b.edges.size()) return false;
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    const GraphEdge &x = a.edges[e], &y = b.edges[e];
    if (x.kind != y.kind) return false;
    if (x.kind == EdgeKind::transition &&
        (a.node(x.from).frame != b.node(y.from).frame || a.node(x.to).frame != b.node(y.to).frame))
      return false;
  }
  return true;
}
}  // namespace

ReviewController::ReviewController(Document* doc, QWidget* view_parent)
    : QObject(view_parent), doc_(doc), inspector_(new TransitionInspector(view_parent)), job_(new MeasureJob(this)) {
  connect(doc_, &Document::graph_changed, this, [this](GraphChange what) {
    if (has(what, GraphChange::graph)) refill();  // the distances arriving leave the table as it is
    measure_if_needed();
  });
  connect(doc_, &Document::database_ready, this, &ReviewController::measure_if_needed);
  connect(doc_, &Document::project_opened, this, [this]() {
    measures_.reset();
    played_.reset();
    refill();
  });
  connect(doc_, &Document::reviews_changed, this, [this]() {
    inspector_->model()->set_reviews(doc_->project().reviews);
    inspector_->refresh();
  });
  connect(job_, &MeasureJob::progress, this, [this](int done, int total) {
    inspector_->show_status(tr("Playing and measuring every transition: %1 of %2").arg(done).arg(total));
  });
  connect(job_, &MeasureJob::finished, this, [this](const std::shared_ptr<const TransitionMeasures>& m) {
    measures_ = m;
    inspector_->show_status(tr("Measured %1 transitions: foot skate over the blend, the largest jump in a joint's "
                               "angular velocity, the largest change of the root's speed")
                                .arg(std::count(m->measured.begin(), m->measured.end(), true)));
    refill();
    measure_if_needed();  // the graph may have changed while it ran
    emit measured();
  });
  connect(job_, &MeasureJob::failed, this, [this](const QString& why) {
    inspector_->show_status(tr("The transitions could not be measured: %1").arg(why));
  });
  connect(inspector_, &TransitionInspector::edge_selected, this, &ReviewController::play);
  connect(inspector_, &TransitionInspector::accept_requested, this, &ReviewController::accept);
  connect(inspector_, &TransitionInspector::reject_requested, this, &ReviewController::reject);
  connect(inspector_, &TransitionInspector::clear_requested, this, &ReviewController::clear);
  connect(inspector_, &TransitionInspector::note_edited, this, &ReviewController::set_note);
  connect(inspector_, &TransitionInspector::speed_changed, this, &ReviewController::speed_changed);
}

bool ReviewController::current_measures(std::vector<TransitionQuality>* quality, std::vector<bool>* measured) const {
  const auto g = doc_->graph();
  if (!g || !measures_ || !same_transitions(*measures_->graph, *g)) return false;
  *quality = measures_->quality;
  *measured = measures_->measured;
  return true;
}

void ReviewController::refill() {
  const int keep = inspector_->selected_edge();
  const auto g = doc_->graph();
  std::vector<TransitionQuality> quality;
  std::vector<bool> measured;
  current_measures(&quality, &measured);
  {
    const QSignalBlocker block(inspector_);  // the selection comes back without playing again
    inspector_->model()->set_graph(g, std::move(quality), std::move(measured), doc_->project().reviews);
    inspector_->refresh();
    if (keep >= 0) inspector_->select_edge(keep);
  }
}

void ReviewController::measure_if_needed() {
  const auto g = doc_->graph();
  const auto db = doc_->built().database;
  if (!g || !db || job_->running()) return;
  if (measures_ && same_transitions(*measures_->graph, *g)) return;
  job_->start(db, g);
}

bool ReviewController::play(int edge) {
  const auto g = doc_->graph();
  const auto db = doc_->built().database;
  if (!g || !db) {
    emit message(tr("The takes of the graph are still loading; try again in a moment"));
    return false;
  }
  try {
    if (!synth_ || synth_db_ != db) {
      synth_ = std::make_unique<Synthesizer>(*db);
      synth_db_ = db;
    }
    played_ = std::make_shared<const PlayedTransition>(play_transition(*synth_, *db, *g, edge));
  } catch (const std::exception& e) {
    emit message(QString::fromUtf8(e.what()));
    return false;
  }
  emit play_requested(edge, played_, inspector_->speed());
  return true;
}

bool ReviewController::mark(int edge, std::optional<TransitionReview::Mark> m, const std::string& note) {
  QString error;
  if (doc_->set_review(edge, m, note, &error)) return true;
  emit message(error);
  return false;
}

bool ReviewController::accept(int edge) {
  const TransitionReview* r = doc_->review_of(edge);
  if (!mark(edge, TransitionReview::Mark::accepted, r ? r->note : std::string())) return false;
  inspector_->step(1);  // on to the next one
  return true;
}

bool ReviewController::reject(int edge) {
  const TransitionReview* r = doc_->review_of(edge);
  if (!mark(edge, TransitionReview::Mark::rejected, r ? r->note : std::string())) return false;
  emit message(tr("Transition %1 rejected: removed from the graph (Edit > Undo brings it back)").arg(edge));
  inspector_->step(1);
  return true;
}

bool ReviewController::clear(int edge) { return mark(edge, std::nullopt, {}); }

bool ReviewController::export_review(const QString& html_path, QString* error,
                                     const std::function<bool(int, int)>& progress) {
  const auto g = doc_->graph();
  const auto db = doc_->built().database;
  ReviewData data;
  if (!g) return *error = tr("There is no motion graph to review: Graph > Build motion graph"), false;
  if (!db || !current_measures(&data.quality, &data.measured))
    return *error =
               tr("The transitions are still being measured (see the Transitions dock); export again when "
                  "that is done"),
           false;
  const Project& project = doc_->project();
  data.graph = g.get();
  data.reviews = project.reviews;
  data.title = project.path.stem().string();
  data.graph_path = project.graph.filename().string();
  const std::filesystem::path html = html_path.toStdString();
  std::filesystem::path csv = html;
  csv.replace_extension(".csv");
  try {
    std::vector<std::filesystem::path> inputs = input_files(project);
    inputs.push_back(project.path);
    check_outputs({{html, "report", FileKind::text}, {csv, "table", FileKind::csv}}, inputs);
    const auto worst = worst_transitions(data, 8);
    const auto pictured = edges_to_picture(worst);
    if (!synth_ || synth_db_ != db) {
      synth_ = std::make_unique<Synthesizer>(*db);
      synth_db_ = db;
    }
    StillRenderer renderer;
    std::map<int, std::string> strips;
    for (std::size_t i = 0; i < pictured.size(); ++i) {
      const PlayedTransition played = play_transition(*synth_, *db, *g, pictured[i]);
      std::vector<int> frames;
      std::vector<QString> captions;
      for (const Still& still : blend_stills(played, db->rate_hz)) {
        frames.push_back(still.frame);
        captions.push_back(QString::fromStdString(still.caption));
      }
      const QImage strip = renderer.strip(synth_->skeleton(), played.motion, frames, captions);
      if (renderer.ok()) {
        QByteArray png;
        QBuffer buffer(&png);
        buffer.open(QIODevice::WriteOnly);
        strip.save(&buffer, "PNG");
        strips[pictured[i]] = png.toStdString();
      }
      if (progress && !progress(static_cast<int>(i) + 1, static_cast<int>(pictured.size())))
        return *error = tr("Export cancelled: nothing was written"), false;
    }
    const std::string stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyy-MM-dd HH:mm")).toStdString();
    write_file_atomic(csv, review_csv(data));
    write_file_atomic(html, review_html(data, worst, strips, csv.filename().string(), stamp));
  } catch (const std::exception& e) {
    *error = QString::fromUtf8(e.what());
    return false;
  }
  emit message(tr("Review report written: %1 (and the table, %2)")
                   .arg(QString::fromStdString(html.string()), QString::fromStdString(csv.filename().string())));
  return true;
}

bool ReviewController::set_note(int edge, const QString& note) {
  const TransitionReview* r = doc_->review_of(edge);
  const std::string text = note.trimmed().toStdString();
  if (r && r->note == text) return true;
  // A note goes with a mark: a transition not reviewed yet is accepted with it.
  return mark(edge, r ? r->mark : TransitionReview::Mark::accepted, text);
}

}  // namespace mg::editor
