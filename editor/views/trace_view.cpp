#include "editor/views/trace_view.h"

#include <QComboBox>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/base/file.h"
#include "core/base/index.h"

namespace mg::editor {
namespace {

QString number(double v) { return std::isfinite(v) ? QString::number(v, 'g', 3) : QStringLiteral("-"); }

const QColor kAxes[3] = {QColor(230, 90, 80), QColor(90, 190, 100), QColor(90, 140, 240)};

}  // namespace

TracePlot::TracePlot(QWidget* parent) : QWidget(parent) { setMinimumSize(160, 90); }

void TracePlot::set_data(std::shared_ptr<const Playback> playback, std::shared_ptr<const Database> db) {
  playback_ = std::move(playback);
  db_ = std::move(db);
  update();
}

void TracePlot::set_site(int site) {
  site_ = site;
  update();
}

void TracePlot::set_time(int t) {
  t_ = t;
  update();
}

void TracePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(32, 34, 40));
  p.setRenderHint(QPainter::Antialiasing);
  const QRectF area = QRectF(rect()).adjusted(34, 8, -8, -20);
  p.setPen(QColor(70, 72, 80));
  p.drawRect(area);
  if (!playback_ || !db_ || playback_->input.frames == 0 || site_ >= playback_->input.sites) return;
  const LiveFrames& in = playback_->input;
  const int span = static_cast<int>(kSeconds * in.rate_hz);
  const int t1 = std::clamp(t_, 0, in.frames - 1), t0 = std::max(0, t1 - span);
  // The value range over what is drawn, input and expected alike.
  double lo = -1, hi = 1;
  auto expected = [&](int t) -> const Eigen::Vector3f* {
    const int f = playback_->walk[ix(t)].frame;
    return f >= 0 && f < db_->frames && site_ < db_->sensor_count() ? &db_->sensor(f, site_) : nullptr;
  };
  for (int t = t0; t <= t1; ++t) {
    const Eigen::Vector3f& a = in.acc_at(t)[site_];
    lo = std::min<double>(lo, a.minCoeff()), hi = std::max<double>(hi, a.maxCoeff());
    if (const Eigen::Vector3f* e = expected(t))
      lo = std::min<double>(lo, e->minCoeff()), hi = std::max<double>(hi, e->maxCoeff());
  }
  auto to_px = [&](int t, double v) {
    return QPointF(area.left() + (t - (t1 - span)) / static_cast<double>(span) * area.width(),
                   area.bottom() - (v - lo) / (hi - lo) * area.height());
  };
  p.setPen(QColor(90, 92, 100));
  p.drawLine(to_px(t1 - span, 0), to_px(t1, 0));
  p.setPen(Qt::lightGray);
  p.drawText(QRectF(0, area.top() - 6, 32, 14), Qt::AlignRight, QString::number(hi, 'f', 1));
  p.drawText(QRectF(0, area.bottom() - 8, 32, 14), Qt::AlignRight, QString::number(lo, 'f', 1));
  p.drawText(QRectF(0, to_px(t1, 0).y() - 7, 32, 14), Qt::AlignRight, QStringLiteral("0 g"));
  for (int axis = 0; axis < 3; ++axis) {
    QPainterPath input, want;
    bool started = false;
    for (int t = t0; t <= t1; ++t) {
      const QPointF q = to_px(t, in.acc_at(t)[site_][axis]);
      t == t0 ? input.moveTo(q) : input.lineTo(q);
      if (const Eigen::Vector3f* e = expected(t)) {
        const QPointF w = to_px(t, (*e)[axis]);
        started ? want.lineTo(w) : want.moveTo(w);
        started = true;
      } else {
        started = false;
      }
    }
    p.setPen(QPen(kAxes[axis], 1.6));
    p.drawPath(input);
    p.setPen(QPen(kAxes[axis], 1.4, Qt::DashLine));
    p.drawPath(want);
  }
  p.setPen(QPen(QColor(255, 80, 80), 1.5));
  p.drawLine(to_px(t1, lo), to_px(t1, hi));
  p.setPen(Qt::lightGray);
  p.drawText(QRectF(area.left(), area.bottom() + 2, area.width(), 16), Qt::AlignLeft,
             tr("x y z, last %1 s: solid the input, dashed the clip's recorded sensor").arg(kSeconds));
}

SearchTraceView::SearchTraceView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* top = new QHBoxLayout;
  header_ = new QLabel(tr("Play a take through the graph (Playback dock) to rewind what the search decided."), this);
  header_->setWordWrap(true);
  header_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  site_ = new QComboBox(this);
  site_->setToolTip(tr("The worn site whose signal is plotted"));
  site_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  export_ = new QPushButton(tr("Export trace..."), this);
  export_->setToolTip(tr("The trace as JSON, one record per frame: what mgtool play --trace writes"));
  export_->setEnabled(false);
  top->addWidget(header_, 1);
  top->addWidget(site_);
  top->addWidget(export_);
  layout->addLayout(top);
  auto* body = new QHBoxLayout;
  plot_ = new TracePlot(this);
  table_ = new QTableWidget(0, 8, this);
  table_->setHorizontalHeaderLabels({tr("#"), tr("way"), tr("into (take:frame)"), tr("labels"), tr("d"),
                                     tr("d / threshold"), tr("d / rival"), tr("verdict")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setToolTip(
      tr("The best way into each motion this frame, best first; the colour is its cost on a log "
         "scale (green a thousandth of the threshold, yellow at it, red at twice it). Click one to "
         "see its pose."));
  table_->setMinimumHeight(60);
  body->addWidget(plot_, 2);
  body->addWidget(table_, 3);
  layout->addLayout(body, 1);
  setMinimumSize(200, 120);

  connect(site_, &QComboBox::currentIndexChanged, plot_, &TracePlot::set_site);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (!playback_ || playback_->walk.empty()) return;
    const QTableWidgetItem* item = table_->item(row, 0);
    if (!item) return;
    emit candidate_activated(playback_->walk[ix(t_)].frame, item->data(Qt::UserRole).toInt());
  });
  connect(export_, &QPushButton::clicked, this, [this]() {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export the search trace"), QString(), tr("JSON (*.json)"));
    QString error;
    if (!path.isEmpty() && !export_trace(path, &error)) QMessageBox::warning(this, tr("Export trace"), error);
  });
}

void SearchTraceView::set_trace(std::shared_ptr<const Playback> playback, std::shared_ptr<const MotionGraph> graph,
                                std::shared_ptr<const Database> db, TraceSource source) {
  playback_ = std::move(playback);
  graph_ = std::move(graph);
  db_ = std::move(db);
  source_ = std::move(source);
  {
    const QSignalBlocker block(site_);
    site_->clear();
    if (db_)
      for (const auto& s : db_->sensor_sites) site_->addItem(QString::fromStdString(s));
  }
  // The site that moves most in the playback, to start with.
  int busiest = 0;
  if (playback_ && playback_->input.frames > 0) {
    double most = -1;
    for (int site = 0; site < playback_->input.sites; ++site) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
      for (int t = 0; t < playback_->input.frames; ++t) {
        const Eigen::Vector3d a = playback_->input.acc_at(t)[site].cast<double>();
        sum += a, sq += a.cwiseProduct(a);
      }
      const double n = playback_->input.frames;
      const double var = (sq / n - (sum / n).cwiseProduct(sum / n)).sum();
      if (var > most) most = var, busiest = site;
    }
  }
  {
    const QSignalBlocker block(site_);
    site_->setCurrentIndex(busiest);
  }
  plot_->set_site(busiest);
  plot_->set_data(playback_, db_);
  export_->setEnabled(playback_ && !playback_->walk.empty());
  show_frame(0);
}

QColor SearchTraceView::cost_colour(double d, double threshold) {
  if (!std::isfinite(d) || !(threshold > 0)) return QColor(200, 200, 200);
  // On a log scale, as the distance matrix: green a thousandth of the threshold and below,
  // yellow at the threshold, red at twice it and above.
  const double l = std::log10(std::max(d, 1e-30) / threshold);
  const double u =
      l <= 0 ? std::clamp((l + 3.0) / 3.0, 0.0, 1.0) * 0.5 : 0.5 + std::clamp(l / std::log10(2.0), 0.0, 1.0) * 0.5;
  return QColor::fromHsvF(static_cast<float>(120.0 * (1.0 - u) / 360.0), 0.45f, 0.97f);
}

QString SearchTraceView::explain(SearchRule rule) {
  switch (rule) {
    case SearchRule::warming_up:
      return tr("warming up: the input window is not full yet, or the sensor's tilt is being calibrated");
    case SearchRule::play_on:
      return tr("play on: no contest this frame, the clip plays on");
    case SearchRule::still:
      return tr("still: the input is below the onset level, nothing may start");
    case SearchRule::playing:
      return tr("playing: the best match is the motion already playing");
    case SearchRule::above_threshold:
      return tr("above threshold: the best match is not close enough to start");
    case SearchRule::no_margin:
      return tr("no margin: the best match is not clearly better than its rival");
    case SearchRule::novel:
      return tr(
          "novel: the best match does not explain the recorded window, or matches worse than the motion's recorded "
          "repetitions match each other (the novelty gates)");
    case SearchRule::unstable:
      return tr("unstable: the best match has not been the best often enough since the onset");
    case SearchRule::off_time:
      return tr("off time: the match is at the wrong phase of its recording, or the onset is too long ago");
    case SearchRule::holding:
      return tr("holding: the best match passes every gate; its streak is not long enough yet");
    case SearchRule::early:
      return tr("early: sure, but the commit delay has not passed");
    case SearchRule::started:
      return tr("started: the best match is played next, through a transition");
    case SearchRule::continued:
      return tr("continued: the clip ended, on along the take");
    case SearchRule::to_rest:
      return tr("to rest: the clip ended with the action over, back to the default pose");
    case SearchRule::to_closest:
      return tr("to closest: the take ended, on into the destination closest to the input");
    case SearchRule::restarted:
      return tr("restarted: nowhere to go, back to the first default ring");
    case SearchRule::searching:
      return tr("searching: the first half of the clip, candidates compared with the input");
    case SearchRule::chose:
      return tr("chose: at the clip's middle, the best under the threshold is taken at its end");
    case SearchRule::fell_back:
      return tr("fell back: at the clip's middle nothing was recognised, to a default ring or on");
    case SearchRule::left:
      return tr(
          "left: the input stopped matching the action shown: back to the default pose, and nothing starts until the "
          "input is still");
  }
  return {};
}

void SearchTraceView::show_frame(int t) {
  table_->setRowCount(0);
  if (!playback_ || playback_->walk.empty() || !graph_ || !db_) return;
  t_ = std::clamp(t, 0, static_cast<int>(playback_->walk.size()) - 1);
  const PlayedFrame& f = playback_->walk[ix(t_)];
  plot_->set_time(t_);
  auto place = [&](int frame) {
    if (frame < 0 || frame >= db_->frames) return QStringLiteral("-");
    const auto& take = db_->takes[ix(db_->take_of(frame))];
    return QStringLiteral("%1:%2").arg(QString::fromStdString(take.name)).arg(frame - take.first);
  };
  auto labels = [&](int clip) {
    QStringList l;
    if (clip >= 0)
      for (const auto& name : graph_->edge(clip).labels) l << QString::fromStdString(name);
    return clip >= 0 && graph_->edge(clip).ring ? tr("default pose") : l.join(QStringLiteral(", "));
  };
  QString text = tr("<b>%1 s, frame %2</b>: clip %3 (%4) at %5. <b>%6</b>")
                     .arg(t_ / db_->rate_hz, 0, 'f', 2)
                     .arg(t_ + 1)  // counted from 1, as the timeline does
                     .arg(f.clip)
                     .arg(labels(f.clip).isEmpty() ? tr("no label") : labels(f.clip).toHtmlEscaped())
                     .arg(place(f.frame).toHtmlEscaped())
                     .arg(explain(f.why.rule).toHtmlEscaped());
  text += tr("<br>d_min %1, threshold %2").arg(number(f.d_min), number(f.threshold));
  if (std::isfinite(f.why.rival)) text += tr(", rival %1 (margin x%2)").arg(number(f.why.rival), number(f.why.margin));
  if (f.why.streak > 0) text += tr(", sure for %1 frames").arg(f.why.streak);
  if (f.left_by >= 0) text += tr("; leaves by edge %1").arg(f.left_by);
  header_->setText(text);
  table_->setRowCount(f.why.count);
  for (int k = 0; k < f.why.count; ++k) {
    const TraceCandidate& c = f.why.top[ix(k)];
    const bool under = c.d < f.threshold;
    const bool margin = !std::isfinite(f.why.rival) || f.why.margin <= 0 || c.d < f.why.margin * f.why.rival;
    const QStringList cells{
        QString::number(k + 1),
        QString::number(c.way),
        place(c.frame),
        labels(c.clip),
        number(c.d),
        f.threshold > 0 ? number(c.d / f.threshold) : QStringLiteral("-"),
        std::isfinite(f.why.rival) && f.why.rival > 0 ? number(c.d / f.why.rival) : QStringLiteral("-"),
        under && margin ? tr("passes d and margin")
        : under         ? tr("passes d")
                        : tr("above threshold")};
    const QColor colour = cost_colour(c.d, f.threshold);
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      item->setBackground(colour);
      item->setForeground(QColor(20, 20, 24));
      if (col == 0) item->setData(Qt::UserRole, c.frame);
      table_->setItem(k, col, item);
    }
  }
  table_->resizeColumnsToContents();
}

QString SearchTraceView::header_text() const { return header_->text(); }

bool SearchTraceView::export_trace(const QString& path, QString* error) const {
  if (!playback_ || !graph_ || !db_) return *error = tr("There is no playback to export"), false;
  try {
    write_file_atomic(path.toStdString(), search_trace_json(*graph_, *db_, *playback_, source_));
  } catch (const std::exception& e) {
    *error = QString::fromUtf8(e.what());
    return false;
  }
  return true;
}

}  // namespace mg::editor
