#include "editor/controllers/playback_controller.h"

#include <QStringList>
#include <algorithm>
#include <cmath>

#include "core/base/index.h"
#include "editor/document/document.h"
#include "editor/jobs/playback_job.h"
#include "editor/views/graph_view.h"
#include "editor/views/playback_panel.h"
#include "editor/views/trace_view.h"

namespace mg::editor {

PlaybackController::PlaybackController(Document* doc, GraphView* graph_view, QWidget* view_parent)
    : QObject(view_parent),
      doc_(doc),
      graph_view_(graph_view),
      panel_(new PlaybackPanel(view_parent)),
      trace_view_(new SearchTraceView(view_parent)),
      job_(new PlaybackJob(this)) {
  connect(panel_, &PlaybackPanel::play_requested, this, [this](int take, const SearchSettings& settings) {
    doc_->set_search_settings(settings);  // what is played with is what the project stores
    QString why;
    if (!start(take, settings, &why)) emit message(why);
  });
  connect(panel_, &PlaybackPanel::cancel_requested, job_, &PlaybackJob::cancel);
  auto show_search = [this]() { panel_->set_settings(doc_->project().search); };
  connect(doc_, &Document::project_opened, this, show_search);
  connect(doc_, &Document::project_opened, this, &PlaybackController::fill_takes);
  connect(doc_, &Document::settings_changed, this, show_search);
  auto update_ready = [this]() { panel_->set_ready(doc_->graph() && doc_->built().database); };
  connect(doc_, &Document::graph_changed, this, update_ready);
  connect(doc_, &Document::database_ready, this, update_ready);
  connect(job_, &PlaybackJob::progress, this, [this](double f) { panel_->set_busy(true, f); });
  connect(job_, &PlaybackJob::failed, this, [this](const QString& m) {
    panel_->set_busy(false);
    panel_->show_step(m);
    emit message(m);
  });
  connect(job_, &PlaybackJob::finished, this, [this](std::shared_ptr<const Playback> p) {
    panel_->set_busy(false);
    show_session(std::move(p), source_);
  });
}

void PlaybackController::fill_takes() {
  QStringList names;
  std::vector<int> indices;
  const Project& p = doc_->project();
  for (std::size_t t = 0; t < p.takes.size(); ++t)
    if (!p.takes[t].sensors.empty() || !p.takes[t].sensor.empty()) {
      names << QString::fromStdString(p.takes[t].name);
      indices.push_back(static_cast<int>(t));
    }
  panel_->set_takes(names, indices);
}

bool PlaybackController::start(int take, const SearchSettings& settings, QString* why) {
  const auto graph = doc_->graph();
  const auto db = doc_->built().database;
  if (!graph || !db) {
    *why = tr("Build the motion graph first (its database is needed to play through it).");
    return false;
  }
  if (job_->running()) {
    *why = tr("A playback is still being computed.");
    return false;
  }
  if (take < 0 || take >= static_cast<int>(doc_->project().takes.size())) {
    *why = tr("The project has no take %1.").arg(take);
    return false;
  }
  panel_->set_busy(true, 0);
  panel_->show_step(tr("Searching and synthesizing..."));
  source_ = {doc_->project().graph.string(), doc_->project().takes[ix(take)].name,
             std::string(search_mode_name(settings.mode))};
  job_->start(doc_->project().takes[ix(take)], graph, db, settings);
  return true;
}

void PlaybackController::show_session(std::shared_ptr<const Playback> playback, const TraceSource& source) {
  if (!playback) return;
  playback_ = std::move(playback);
  trace_view_->set_trace(playback_, doc_->graph(), doc_->built().database, source);
  edges_.clear();
  for (const auto& f : playback_->walk)
    if (edges_.empty() || edges_.back() != f.clip) edges_.push_back(f.clip);
  emit ready(playback_);
}

void PlaybackController::show_frame(int frame) {
  if (!playback_ || frame < 0 || playback_->walk.empty()) {
    if (!graph_view_->walk().empty()) graph_view_->set_walk({});
    return;
  }
  const auto g = doc_->graph();
  const PlayedFrame& f = playback_->walk[ix(std::clamp(frame, 0, static_cast<int>(playback_->walk.size()) - 1))];
  trace_view_->show_frame(frame);
  graph_view_->set_walk(edges_, f.clip);
  graph_view_->set_cursor(f.frame);
  QString labels;
  if (g && f.clip >= 0 && f.clip < static_cast<int>(g->edges.size())) {
    QStringList l;
    for (const auto& name : g->edge(f.clip).labels) l << QString::fromStdString(name);
    labels = g->edge(f.clip).ring ? tr("default pose") : l.join(QStringLiteral(", "));
  }
  panel_->show_step(tr("clip %1 (%2)\nnode %3\nd_min %4   threshold %5")
                        .arg(f.clip)
                        .arg(labels.isEmpty() ? tr("no label") : labels)
                        .arg(f.node)
                        .arg(std::isfinite(f.d_min) ? QString::number(f.d_min, 'g', 3) : tr("none yet"))
                        .arg(f.threshold, 0, 'g', 3));
}

}  // namespace mg::editor
