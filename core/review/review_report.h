#pragma once
// The review report: a self-contained HTML page a supervisor can send (the review's progress,
// each quality measure's spread, the worst transitions by each measure with a strip of stills
// of their blends, the pruning summary), and every transition as a CSV table. The stills are
// made by whoever calls (the editor's offscreen renderer) and handed in as PNG bytes, embedded
// as data: URIs. Format and columns: docs/file-formats.md, "Review report".
#include <map>
#include <string>
#include <vector>

#include "core/base/index.h"
#include "core/database/project.h"
#include "core/graph/motion_graph.h"
#include "core/review/transition_quality.h"

namespace mg {

/// What the report is of: the graph, its transitions' measures (per edge: measured[e] false
/// when not measured) and the project's reviews.
struct ReviewData {
  std::string title;       ///< the project's name
  std::string graph_path;  ///< the graph file, as named in the report
  const MotionGraph* graph = nullptr;
  std::vector<TransitionQuality> quality;
  std::vector<bool> measured;
  std::vector<TransitionReview> reviews;
  bool measured_at(int edge) const { return ix(edge) < measured.size() && measured[ix(edge)]; }
};

/// The measures the report ranks by, in report order: key (as in mgtool review's JSON), heading
/// and unit.
struct ReportMeasure {
  const char* key;
  const char* heading;
  const char* unit;
  double (*value)(const TransitionQuality&);
};
const std::vector<ReportMeasure>& report_measures();

/// Per measure of report_measures(), the `n` kept and measured transitions with the highest
/// values (above zero), highest first; of near-copies (both cuts within the graph's window of a
/// transition listed, or from the same default ring to within the window) only the first is
/// listed.
std::vector<std::vector<int>> worst_transitions(const ReviewData& data, int n);
/// The edges of `worst`, each once, in the order they first appear: the transitions that need
/// a strip of stills.
std::vector<int> edges_to_picture(const std::vector<std::vector<int>>& worst);

/// The stills a transition's strip shows: half a second of the source before the cut, the last
/// source frame, a third and two thirds into the blend, its end, and half a second of the
/// destination after it (indices into played.motion, clamped, repeats dropped), captioned.
struct Still {
  int frame = 0;
  std::string caption;
};
std::vector<Still> blend_stills(const PlayedTransition& played, double rate_hz);

/// Every transition (kept and removed) as CSV: one header line, then one line per transition
/// edge in edge order. Columns: edge, from_node, to_node, source_take, source_frame,
/// destination_take, destination_frame, labels (';' between), distance, turn_deg, foot_skate_cm,
/// max_angular_velocity_jump_dps, root_speed_change_mps (empty when not measured), status
/// ("kept" or the removal reason), review (unreviewed, accepted, rejected), note.
std::string review_csv(const ReviewData& data);

/// The HTML page. `strips`: PNG bytes of a transition's stills by edge (a worst transition
/// without one gets a line saying so); `csv_name`: the CSV's file name, linked from the page
/// (empty: none); `stamp`: when it was made, as shown.
std::string review_html(const ReviewData& data, const std::vector<std::vector<int>>& worst,
                        const std::map<int, std::string>& strips, const std::string& csv_name,
                        const std::string& stamp);

}  // namespace mg
