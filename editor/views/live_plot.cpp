#include "editor/views/live_plot.h"

#include <QPainter>
#include <QPainterPath>
#include <algorithm>

#include "core/base/index.h"
#include "editor/jobs/live_job.h"

namespace mg::editor {

namespace {
constexpr double kLeft = 34, kRight = 8, kTop = 18, kBottom = 16, kGap = 6;
constexpr double kRangeG = 2;  // each band from -2 to +2 g
}  // namespace

LivePlot::LivePlot(QWidget* parent) : QWidget(parent) {
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Preferred);
  setToolTip(
      tr("The last 5 s: each controller's acceleration, x, y and z, as the search sees it (blue) and the "
         "database's at the frames the avatar plays (orange)"));
}

void LivePlot::set_sites(const QStringList& sites) {
  sites_ = sites;
  clear();
  updateGeometry();
}

void LivePlot::clear() {
  times_.clear();
  input_.clear();
  database_.clear();
  update();
}

void LivePlot::add(const LiveFrame& f) {
  if (f.input_g.size() != static_cast<std::size_t>(sites_.size())) return;
  times_.push_back(f.time_s);
  input_.push_back(f.input_g);
  database_.push_back(f.database_g);
  while (!times_.empty() && times_.front() < f.time_s - kSpanS) {
    times_.pop_front();
    input_.pop_front();
    database_.pop_front();
  }
  update();
}

void LivePlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(30, 32, 38));
  p.setPen(QColor(200, 200, 200));
  p.drawText(QPointF(kLeft, 13), tr("x, y, z: live (blue), database at the frame played (orange)"));
  const int n = static_cast<int>(sites_.size());
  if (n == 0) return;
  const double t1 = times_.empty() ? kSpanS : std::max(kSpanS, times_.back()), t0 = t1 - kSpanS;
  const double band = (height() - kTop - kBottom - kGap * (n - 1)) / n;
  const double w = width() - kLeft - kRight;
  for (int s = 0; s < n; ++s) {
    const QRectF area(kLeft, kTop + s * (band + kGap), w, band);
    p.setPen(QColor(70, 74, 82));
    p.drawRect(area);
    const auto y = [&](double g) {
      return area.center().y() - std::clamp(g, -kRangeG, kRangeG) / (2 * kRangeG) * area.height();
    };
    p.drawLine(QPointF(area.left(), y(0)), QPointF(area.right(), y(0)));
    p.setPen(QColor(150, 150, 150));
    p.drawText(QPointF(2, y(1) + 4), tr("1 g"));
    p.drawText(QPointF(2, y(0) + 4), tr("0"));
    p.drawText(QPointF(area.left() + 4, area.top() + 12), sites_[s]);
    // The database's under the input's, wider, so that where they agree both still show.
    const auto curve = [&](const std::deque<std::vector<Eigen::Vector3f>>& v, QRgb colour, double pen) {
      p.setPen(QPen(QColor::fromRgba(colour), pen));
      for (int axis = 0; axis < 3; ++axis) {
        QPainterPath path;
        for (std::size_t i = 0; i < times_.size(); ++i) {
          const QPointF q(area.left() + (times_[i] - t0) / kSpanS * w, y(v[i][ix(s)][axis]));
          if (i == 0)
            path.moveTo(q);
          else
            path.lineTo(q);
        }
        p.drawPath(path);
      }
    };
    p.save();
    p.setClipRect(area);
    curve(database_, kDatabase, 3.0);
    curve(input_, kInput, 1.2);
    p.restore();
  }
  p.setPen(QColor(200, 200, 200));
  p.drawText(QPointF(kLeft, height() - 3), tr("%1 s").arg(t0, 0, 'f', 1));
  p.drawText(QPointF(width() - kRight - 44, height() - 3), tr("%1 s").arg(t1, 0, 'f', 1));
}

}  // namespace mg::editor
