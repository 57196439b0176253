#pragma once
// How good each transition of a motion graph looks once played: the motion the Synthesizer makes
// for it (the source clip's last second, the blend, the destination's first second), and three
// measures of that motion a supervisor can sort by. Definitions (docs/motion-graph.md,
// "Transition quality"):
//
// - foot skate, cm: for each foot joint, the horizontal distance the blended foot travels
//   between consecutive frames of the blend (and the frame before it) at which both clips being
//   blended plant that foot: low (within kPlantedHeight of the lowest that foot gets in its
//   take) and slow (horizontal speed under kPlantedSpeed in its take). The worst foot.
// - angular velocity jump, deg/s: the largest change between consecutive frames of any joint's
//   angular velocity (a vector: the turn from one frame to the next, times the rate), over the
//   blend and one frame either side of it.
// - root speed change, m/s: the largest change between consecutive frames of the root's
//   horizontal velocity (a vector) over the same frames.
//
// A still pose has none of the three; a clip played on without a cut only what the clip itself
// does.
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "core/database/database.h"
#include "core/database/project.h"
#include "core/graph/motion_graph.h"
#include "core/mocap/motion.h"
#include "core/runtime/synthesizer.h"

namespace mg {

inline constexpr double kPlantedHeight = 0.05;  ///< m above the foot's lowest in its take
inline constexpr double kPlantedSpeed = 0.3;    ///< m/s, horizontal

/// Transition `edge`'s two cuts as a review names them (take and frame of the take at the
/// database rate; the mark and note left empty). The edge must be in the graph.
TransitionReview review_key(const MotionGraph& graph, int edge);
/// Per edge of `graph`, the index into `reviews` of the review of that transition (matched by
/// review_key), or -1 (no review, or no transition). One pass over each.
std::vector<int> reviews_by_edge(const MotionGraph& graph, const std::vector<TransitionReview>& reviews);
/// Per node, the labels of the alive clips leaving it (what a transition into it leads into),
/// each once, in edge order.
std::vector<std::vector<std::string>> labels_into(const MotionGraph& graph);

/// A transition as the Synthesizer plays it.
struct PlayedTransition {
  Motion motion;            ///< at the database rate: lead-in frames of the source, then the destination
  std::vector<int> frames;  ///< the database frame pushed for each frame of `motion`
  int jump = 0;             ///< index in `motion` of the destination's first frame (where the blend starts)
  int blend = 0;            ///< frames blended from `jump` on
};

/// Plays transition `edge` of `graph` (built from `db`): up to `lead_s` of the source take
/// before the cut, then the destination from its cut, `lead_s` past the end of the blend (each
/// side clamped to its take). Throws InvalidArgument when the edge is no transition.
PlayedTransition play_transition(const Database& db, const MotionGraph& graph, int edge, double lead_s = 1.0,
                                 const SynthParams& params = {});

struct TransitionQuality {
  double foot_skate_cm = 0;
  double max_angular_velocity_jump_dps = 0;
  double root_speed_change_mps = 0;
};

/// The skeleton's foot joints: those named foot, ankle or heel (any case; end sites excluded);
/// without any, the parents of the two lowest end sites at rest.
std::vector<int> foot_joints(const Skeleton& skeleton);

/// Horizontal (x, z) path length in cm of `foot` over the steps from frame f - 1 to f at which
/// `planted` holds at both frames, for f in [first, last).
double foot_skate_cm(const std::vector<Eigen::Vector3d>& foot, const std::vector<bool>& planted, int first, int last);
/// The largest change, over frames f in [first, last), of any joint's angular velocity from
/// frame f - 1 to f (velocities from f - 2 to f - 1 and from f - 1 to f), deg/s. End sites
/// excluded; frames before 2 are skipped.
double max_angular_velocity_jump_dps(const Skeleton& skeleton, const Motion& motion, int first, int last);
/// The largest change of the root's horizontal velocity over the same frames, m/s.
double root_speed_change_mps(const Motion& motion, int first, int last);

/// What the measures need of the database, computed once: per take and foot joint, its
/// positions in the take's own space, lowest height and planted frames.
class TransitionMeter {
 public:
  /// Throws InvalidArgument when the database has no skeletal takes.
  explicit TransitionMeter(const Database& db);
  TransitionQuality measure(const PlayedTransition& played) const;
  const std::vector<int>& feet() const { return feet_; }
  /// Whether `foot` (an index into feet()) is planted at database frame `frame`.
  bool planted(int frame, int foot) const;

 private:
  const Database& db_;
  Skeleton skeleton_;
  std::vector<int> feet_;
  std::vector<std::vector<bool>> planted_;  ///< per foot, per database frame
};

/// The same through a Synthesizer made once (reset before the transition is played).
PlayedTransition play_transition(Synthesizer& synthesizer, const Database& db, const MotionGraph& graph, int edge,
                                 double lead_s = 1.0);

struct MeasuredTransition {
  int edge = -1;
  TransitionQuality quality;
};

/// Every alive transition of `graph` (with `removed_too`, every transition) played and
/// measured, in edge order (threads: 0 for the machine's cores). `progress(done, total)` may
/// return false to stop (Cancelled is thrown).
std::vector<MeasuredTransition> measure_transitions(const Database& db, const MotionGraph& graph, unsigned threads = 0,
                                                    const std::function<bool(std::size_t, std::size_t)>& progress = {},
                                                    bool removed_too = false);

}  // namespace mg
