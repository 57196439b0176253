#include "core/review/review_report.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/base/index.h"
#include "core/base/text.h"
#include "core/review/pruning_summary.h"

namespace mg {
namespace {

using text::csv_field;
using text::html_escape;

bool kept_transition(const GraphEdge& e) { return e.kind == EdgeKind::transition && e.alive(); }

// The kept transitions that were measured, in edge order.
std::vector<int> kept_measured(const ReviewData& data) {
  std::vector<int> out;
  for (int e = 0; e < static_cast<int>(data.graph->edges.size()); ++e)
    if (kept_transition(data.graph->edge(e)) && data.measured_at(e)) out.push_back(e);
  return out;
}

// Per edge, its review (null: none), matched once for the whole report.
std::vector<const TransitionReview*> reviews_of(const ReviewData& data) {
  std::vector<const TransitionReview*> out;
  for (int i : reviews_by_edge(*data.graph, data.reviews)) out.push_back(i >= 0 ? &data.reviews[ix(i)] : nullptr);
  return out;
}

std::string number(double v, int digits = 4) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : ""; }

std::string mark_of(const TransitionReview* r) { return r ? to_string(r->mark) : "unreviewed"; }

// Quantile q of sorted values (linear between neighbours).
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

const char* kStyle = R"(
body { font: 14px/1.45 system-ui, sans-serif; margin: 24px auto; max-width: 1100px; color: #1d1f24; padding: 0 16px; }
h1 { font-size: 22px; margin-bottom: 4px; } h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ccd; }
h3 { font-size: 15px; margin: 18px 0 6px; }
.meta { color: #556; } table { border-collapse: collapse; margin: 8px 0; }
th, td { border: 1px solid #ccd; padding: 3px 8px; text-align: left; } td.n, th.n { text-align: right; }
.card { border: 1px solid #ccd; border-radius: 6px; padding: 8px 10px; margin: 10px 0; background: #f8f8fb; }
.card img { display: block; max-width: 100%; margin-top: 6px; border-radius: 4px; }
.accepted { color: #17733a; font-weight: 600; } .rejected { color: #b3261e; font-weight: 600; }
.unreviewed { color: #667; } .missing { color: #b3261e; }
)";

}  // namespace

const std::vector<ReportMeasure>& report_measures() {
  static const std::vector<ReportMeasure> m{
      {"foot_skate_cm", "Foot skate", "cm", [](const TransitionQuality& q) { return q.foot_skate_cm; }},
      {"max_angular_velocity_jump_dps", "Angular velocity jump", "deg/s",
       [](const TransitionQuality& q) { return q.max_angular_velocity_jump_dps; }},
      {"root_speed_change_mps", "Root speed change", "m/s",
       [](const TransitionQuality& q) { return q.root_speed_change_mps; }}};
  return m;
}

std::vector<std::vector<int>> worst_transitions(const ReviewData& data, int n) {
  std::vector<std::vector<int>> out;
  const MotionGraph& g = *data.graph;
  for (const ReportMeasure& m : report_measures()) {
    std::vector<int> edges = kept_measured(data);
    std::stable_sort(edges.begin(), edges.end(),
                     [&](int a, int b) { return m.value(data.quality[ix(a)]) > m.value(data.quality[ix(b)]); });
    // Neighbouring cuts make near-copies of a transition (a ring's nodes, the candidates of one
    // pair of windows): one of each is listed.
    std::vector<int> listed;
    for (int e : edges) {
      if (static_cast<int>(listed.size()) >= n || !(m.value(data.quality[ix(e)]) > 0)) break;
      const bool copy = std::any_of(listed.begin(), listed.end(), [&](int o) {
        const GraphNode &a = g.node(g.edge(e).from), &b = g.node(g.edge(o).from);
        const bool same_source = std::abs(a.frame - b.frame) <= g.params.window || (a.ring >= 0 && a.ring == b.ring);
        return same_source && std::abs(g.node(g.edge(e).to).frame - g.node(g.edge(o).to).frame) <= g.params.window;
      });
      if (!copy) listed.push_back(e);
    }
    out.push_back(std::move(listed));
  }
  return out;
}

std::vector<int> edges_to_picture(const std::vector<std::vector<int>>& worst) {
  std::vector<int> out;
  for (const auto& list : worst)
    for (int e : list)
      if (std::find(out.begin(), out.end(), e) == out.end()) out.push_back(e);
  return out;
}

std::vector<Still> blend_stills(const PlayedTransition& played, double rate_hz) {
  const int n = played.motion.frames;
  if (n <= 0) return {};
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * rate_hz)));
  const int cut = played.jump, end = played.jump + played.blend;
  const std::vector<Still> wanted{{cut - half, "-0.5 s"},
                                  {cut - 1, "last before the cut"},
                                  {cut + played.blend / 3, "blend 1/3"},
                                  {cut + 2 * played.blend / 3, "blend 2/3"},
                                  {end, "blend end"},
                                  {end + half, "+0.5 s"}};
  std::vector<Still> out;
  for (Still s : wanted) {
    s.frame = std::clamp(s.frame, 0, n - 1);
    if (out.empty() || out.back().frame != s.frame) out.push_back(std::move(s));
  }
  return out;
}

std::string review_csv(const ReviewData& data) {
  const MotionGraph& g = *data.graph;
  std::string out =
      "edge,from_node,to_node,source_take,source_frame,destination_take,destination_frame,labels,distance,turn_deg,"
      "foot_skate_cm,max_angular_velocity_jump_dps,root_speed_change_mps,status,review,note\n";
  const auto labels = labels_into(g);
  const auto review = reviews_of(data);
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
    const GraphEdge& edge = g.edge(e);
    if (edge.kind != EdgeKind::transition) continue;
    const TransitionReview key = review_key(g, e);
    std::string joined;
    for (const auto& l : labels[ix(edge.to)]) joined += (joined.empty() ? "" : ";") + l;
    const bool known = data.measured_at(e);
    const TransitionQuality q = known ? data.quality[ix(e)] : TransitionQuality{};
    const TransitionReview* r = review[ix(e)];
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e, edge.from, edge.to,
                       csv_field(key.from_take), key.from_frame, csv_field(key.to_take), key.to_frame,
                       csv_field(joined), number(edge.distance, 9), number(edge.alignment.theta * 180 / M_PI, 6),
                       known ? number(q.foot_skate_cm, 6) : "", known ? number(q.max_angular_velocity_jump_dps, 6) : "",
                       known ? number(q.root_speed_change_mps, 6) : "", edge.alive() ? "kept" : to_string(edge.removed),
                       mark_of(r), csv_field(r ? r->note : ""));
  }
  return out;
}

std::string review_html(const ReviewData& data, const std::vector<std::vector<int>>& worst,
                        const std::map<int, std::string>& strips, const std::string& csv_name,
                        const std::string& stamp) {
  const MotionGraph& g = *data.graph;
  const auto review = reviews_of(data);
  int total = 0, accepted = 0, rejected = 0, measured = 0;
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
    const GraphEdge& edge = g.edge(e);
    const bool counted =
        kept_transition(edge) || (edge.kind == EdgeKind::transition && edge.removed == Removal::rejected);
    if (!counted) continue;
    ++total;
    measured += data.measured_at(e);
    if (const TransitionReview* r = review[ix(e)])
      (r->mark == TransitionReview::Mark::accepted ? accepted : rejected) += 1;
  }
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>";
  h += html_escape("Transition review: " + data.title) + "</title>\n<style>" + kStyle + "</style></head><body>\n";
  h += "<h1>" + html_escape("Transition review: " + data.title) + "</h1>\n";
  h += fmt::format("<p class=\"meta\">Graph {} &middot; made {} by Motion Graph Studio</p>\n",
                   html_escape(data.graph_path), html_escape(stamp));
  h += fmt::format(
      "<p>{} transitions to review (kept, and rejected by review): <b>{} reviewed</b>, {} accepted, {} rejected, {} "
      "unreviewed. {} measured.",
      total, accepted + rejected, accepted, rejected, total - accepted - rejected, measured);
  if (!csv_name.empty()) h += fmt::format(" Every transition is in <a href=\"{0}\">{0}</a>.", html_escape(csv_name));
  h += "</p>\n";

  // Each measure's spread over the kept, measured transitions.
  h += "<h2>Quality measures</h2>\n<table><tr><th>measure</th><th class=\"n\">median</th><th class=\"n\">95th "
       "percentile</th><th class=\"n\">worst</th></tr>\n";
  for (const ReportMeasure& m : report_measures()) {
    std::vector<double> v;
    for (int e : kept_measured(data)) v.push_back(m.value(data.quality[ix(e)]));
    std::sort(v.begin(), v.end());
    h += fmt::format("<tr><td>{} ({})</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>\n",
                     m.heading, m.unit, number(quantile(v, 0.5), 3), number(quantile(v, 0.95), 3),
                     number(v.empty() ? std::nan("") : v.back(), 3));
  }
  h += "</table>\n";

  // The worst transitions, each with its strip.
  const auto labels = labels_into(g);
  h += "<h2>The worst transitions</h2>\n<p class=\"meta\">Each strip: the source before the cut, the blend, the "
       "destination after it, as the synthesizer plays them.</p>\n";
  for (std::size_t k = 0; k < worst.size() && k < report_measures().size(); ++k) {
    const ReportMeasure& m = report_measures()[k];
    h += fmt::format("<h3>By {} ({})</h3>\n", html_escape(m.heading), m.unit);
    if (worst[k].empty()) h += fmt::format("<p>No measured transition has any {}.</p>\n", text::to_lower(m.heading));
    for (int e : worst[k]) {
      const GraphEdge& edge = g.edge(e);
      const TransitionReview key = review_key(g, e);
      const TransitionReview* r = review[ix(e)];
      const TransitionQuality& q = data.quality[ix(e)];
      std::string joined;
      for (const auto& l : labels[ix(edge.to)]) joined += (joined.empty() ? "" : ", ") + l;
      h += fmt::format(
          "<div class=\"card\" id=\"t{}-{}\"><b>Transition {}</b>: {}:{} &rarr; {}:{}{} &middot; D {} "
          "&middot; foot skate {} cm, angular velocity jump {} deg/s, root speed change {} m/s &middot; "
          "<span class=\"{}\">{}</span>",
          k, e, e, html_escape(key.from_take), key.from_frame, html_escape(key.to_take), key.to_frame,
          joined.empty() ? "" : " [" + html_escape(joined) + "]", number(edge.distance, 3), number(q.foot_skate_cm, 3),
          number(q.max_angular_velocity_jump_dps, 3), number(q.root_speed_change_mps, 3), mark_of(r), mark_of(r));
      if (r && !r->note.empty()) h += "<br>Note: " + html_escape(r->note);
      const auto strip = strips.find(e);
      if (strip != strips.end())
        h += fmt::format("<img class=\"strip\" alt=\"stills of transition {}\" src=\"data:image/png;base64,{}\">", e,
                         text::base64(strip->second));
      else
        h += "<br><span class=\"missing\">No stills: the transition could not be rendered.</span>";
      h += "</div>\n";
    }
  }

  // What pruning removed.
  const PruningSummary s = pruning_summary(g);
  h += "<h2>Pruning summary</h2>\n";
  h += fmt::format("<p>Kept: {} nodes, {} clips, {} transitions, {} self loops.</p>\n", s.kept_nodes, s.kept_clips,
                   s.kept_transitions, s.kept_self_loops);
  h += "<table><tr><th>reason</th><th class=\"n\">nodes</th><th class=\"n\">clips</th><th "
       "class=\"n\">transitions</th><th class=\"n\">self loops</th></tr>\n";
  for (const PruningGroup& grp : s.reasons)
    h += fmt::format(
        "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td "
        "class=\"n\">{}</td></tr>\n",
        to_string(grp.reason), grp.nodes.size(), grp.clips.size(), grp.transitions.size(), grp.self_loops.size());
  h += "</table>\n";
  const auto lost = s.labels_that_lost_clips();
  if (lost.empty()) {
    h += "<p>No label lost a clip.</p>\n";
  } else {
    h += "<table><tr><th>label</th><th class=\"n\">clips removed</th><th class=\"n\">of</th></tr>\n";
    for (const LabelLoss* l : lost)
      h += fmt::format("<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>\n", html_escape(l->label),
                       l->removed_clips.size(), l->clips);
    h += "</table>\n";
  }
  // A line for a reader (and a test) to see that every still loaded.
  h += "<p id=\"stills\" class=\"meta\"></p>\n<script>\nwindow.addEventListener('load', function () {\n"
       "  var all = document.querySelectorAll('img.strip'), ok = 0;\n"
       "  all.forEach(function (i) { if (i.complete && i.naturalWidth > 0) ok++; });\n"
       "  var p = document.getElementById('stills');\n"
       "  p.textContent = ok + ' of ' + all.length + ' strips of stills shown';\n"
       "  p.dataset.shown = ok; p.dataset.total = all.length;\n});\n</script>\n</body></html>\n";
  return h;
}

}  // namespace mg
