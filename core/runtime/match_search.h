#pragma once
// Our online search (`match` mode). Where the published search compares the input window only
// with the first frames of each destination clip and decides at the middle of the current clip
// (so the avatar always starts an action a window plus half a clip late), this mode:
//
// - matches the input window against the window ending at every frame of the database, kept up
//   to date incrementally in O(frames x sites) per input frame: each diagonal of the
//   (input time, database frame) distance table is a running sum, one term added and one
//   removed per step;
// - looks for the user's motion anywhere inside the first `horizon_s` of every clip chain a way
//   out of the current node leads to, and enters the chain at the matched frame, so the avatar
//   is where the user is instead of at the start of the clip;
// - requires motion onset (the input window must not be still) and a label whose best match is
//   under the threshold and clearly better than every other label's and than rest's (`margin`)
//   for `hold` consecutive frames: confidence with hysteresis, against flicker and false starts.
//   Optionally (`evidence`) a label that wins by far starts sooner: the log ratios of its wins
//   are summed, as a sequential test would, and reaching `evidence` ends the hold.
//   At rest the motion must also have been the best in a share of the frames since the input's
//   onset (`stability`); after an onset that came at rest, the matched frame must lie as far
//   into its recording as the user is into theirs (`phase_s`) and the start must come soon
//   after the onset (`start_within_s`; with a commit delay, not before `start_after_s`).
//   Optionally (`fit`) the match must also explain most of the matched database window's
//   variance (a novelty gate against motions the database does not hold).
//   Rest is the default ring's frames and every still database window, wherever it lies (the
//   still start of a take labelled with its action is still rest), and every frame of a filler
//   (`fillers`: labels of other motions held as rivals, never started or played);
// - optionally (`verify`) verifies the action while it plays: the input must keep matching the
//   motion shown near the frame shown; when it has not for `verify_s`, the avatar goes back to
//   the default pose at once and nothing starts until the input is still;
// - returns to the default ring as soon as the input has stayed below the onset level for
//   `still_s` and the clip being played has ended its action, at the first node with a way into
//   the ring (else through a destination that shows no action, else straight to the ring);
// - adds the angular rate (weighted, gyro_weight) to the distance when the database and the
//   input both have gyroscopes;
// - matches at several tempi (`tempi`): the database's signals resampled per take, each with its
//   own running sums, a frame's distance the least over them;
// - calibrates the sensor's tilt: the input's gravity direction while still is turned onto the
//   database's gravity direction at the default pose (the rest pose the session starts in).
//
// The parts, each readable and tested alone: the per-frame table (frame_table.h), the running
// window distances and the input history (window_distances.h), the start decision (StartRule
// below), and the graph navigation shared with the paper mode (GraphWays, local_search.h).
//
// Labels are the graph's: a frame belongs to the action label that covers it; unlabelled frames
// (the still starts and ends of takes) and ring frames are rest. With no labels, each take is
// its own motion.
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "core/base/index.h"
#include "core/runtime/acceptance.h"
#include "core/runtime/frame_table.h"
#include "core/runtime/local_search.h"
#include "core/runtime/search_settings.h"
#include "core/runtime/window_distances.h"

namespace mg {

/// The decision to start a motion, or to interrupt the one playing: confidence with hysteresis.
/// Each frame the best motion is `confident` when it passes every gate (onset, threshold,
/// margin over its rival, and the novelty, stability and timing rules); the same motion confident
/// frame after frame builds a streak, and with the evidence rule the summed ln(rival / d) of the
/// streak. Any frame that is not confident ends the streak.
class StartRule {
 public:
  explicit StartRule(const MatchParams& p)
      : hold_(p.hold), hold_min_(p.hold_min), hold_interrupt_(p.hold_interrupt), evidence_level_(p.evidence) {}
  /// One frame of the contest. True when `motion` is sure: its streak has reached `hold`
  /// (`hold_interrupt` while another motion plays), or at rest `hold_min` frames with the
  /// evidence reached.
  bool push(bool confident, int motion, double d, double rival, bool playing);
  void clear() { candidate_ = -1, streak_ = 0, evidence_ = 0; }
  int streak() const { return streak_; }

 private:
  int hold_, hold_min_, hold_interrupt_;
  double evidence_level_;
  int candidate_ = -1, streak_ = 0;
  double evidence_ = 0;  ///< sum of ln(rival / d) over the streak
};

class MatchSearch final : public LocalSearch {
 public:
  /// Throws InvalidArgument for parameters out of range, fillers that are not labels of the
  /// database, or a graph that does not fit it.
  MatchSearch(const MotionGraph& graph, const Database& db, const MatchParams& params = {});
  void reset(int node = -1) override;
  SearchStep step(const Eigen::Vector3f* input, const Eigen::Vector3f* gyro = nullptr) override;
  /// The gyroscope term is in use: the database has measured rates at every frame and the
  /// input gave rates with its first frame.
  bool uses_gyro() const { return use_gyro_; }
  std::string_view mode() const override { return "match"; }

  /// d (as thresholded) of the current input window against the window ending at `frame`.
  double distance_at(int frame) const;
  /// Variance of the database window ending at `frame` about its mean, in the units of d (with
  /// the weighted rates when the gyroscope term is in use): the scale of the novelty gate.
  double variance_at(int frame) const;
  /// The tilt correction applied to a site's input (identity until calibrated).
  const Eigen::Quaternionf& calibration(int site) const { return tilt_[ix(site)]; }
  const MatchParams& params() const { return params_; }
  /// The motion class a database frame belongs to (-1: rest), as the search counts them.
  int motion_of(int frame) const { return frame < 0 || frame >= db_.frames ? -1 : table_.motion[ix(frame)]; }
  /// Fraction of the frames since the input's onset in which `motion` was the best (0 while the
  /// input is below the onset level): what `stability` is compared with.
  double best_share(int motion) const;
  /// Seconds from the onset of the recorded motion a database frame belongs to (negative below
  /// the onset level: the time to the next onset in its take): what `phase_s` compares with the
  /// user's time since onset. An onset is where the window reaches the onset level, the same rule
  /// as the input's, so each repetition of a take has its own.
  double since_motion_onset(int frame) const { return table_.since_onset[ix(frame)]; }

 private:
  /// The best match of one motion class among the candidates.
  struct Best {
    double d = std::numeric_limits<double>::infinity();
    int way = -1, frame = -1;
  };
  /// The candidates ranked by motion class: each class's best, the best class and the next
  /// class's d, and rest's (still windows and fillers).
  struct Ranking {
    std::vector<Best> best;
    int first = -1;
    double second = std::numeric_limits<double>::infinity();
    double rest = std::numeric_limits<double>::infinity();
  };
  /// The database frames in the first horizon_s of the chains the ways out of a node lead to,
  /// packed for the ranking that reads them every step: per frame its way, what it counts as
  /// (kRest, kSkip or its motion class) and its copy frame at each tempo.
  struct Candidates {
    static constexpr int kRest = -2, kSkip = -1;
    std::vector<int> frame, way, kind;
    std::vector<int> copies;  ///< tempi per frame
  };

  int clip_leaving(int node) const { return ways_.clip_leaving(node); }
  /// The clip of the chain from `node` that holds `frame`, or -1.
  int clip_at(int node, int frame) const;
  bool same_take(int a, int b) const;
  const Candidates& candidates(int node) const;
  void calibrate(const Eigen::Vector3f* input);
  Ranking rank(int from);
  /// What the best motion must beat by the margin: at rest the next motion and rest (the default
  /// pose included); during an action the motion playing (near the frame shown, with track_window_s).
  double rival_of(const Ranking& r, int playing) const;
  /// The gates of a start from rest besides the distances: stability, and the phase and timing
  /// rules after an onset at rest (`early`: the commit delay has not passed).
  bool stable(int motion, int playing) const;
  bool timely(const Best& b, int playing, bool* early) const;
  /// d of the input against the motion shown, least within `seconds` of the frame shown in its
  /// take (verification, and interrupts with track_window_s).
  double shown_match(double seconds) const;
  /// At the end of the clip playing: on along the take, back to rest, or to a destination.
  void play_on(const GraphEdge& c, SearchStep& out);
  void enter(int clip, int frame);
  int way_to_rest(int node) const;
  int continue_way(int node) const;
  bool shows_filler(int clip) const;  ///< the clip holds a frame of a filler motion

  const MotionGraph& g_;
  const Database& db_;
  MatchParams params_;
  int W_ = 1, H_ = 1, S_ = 1, still_frames_ = 1;
  GraphWays ways_;
  FrameTable table_;
  AcceptanceLimits accept_;  ///< per motion class (empty: the acceptance model is off)
  int ring_node_ = -1;       ///< gateway of the first default ring (its exits reach every motion)
  WindowDistances distances_;
  InputHistory history_;
  /// Per node, built when first needed (for the ring's nodes with the search); nodes whose ways
  /// reach the same frames share one list (every node of a default ring does).
  mutable std::unordered_map<int, std::shared_ptr<const Candidates>> candidates_;
  mutable std::vector<std::shared_ptr<const Candidates>> distinct_candidates_;
  double slow_tempo_ = 1, fast_tempo_ = 1;  ///< the least and greatest of params_.tempi
  bool db_gyro_ = false, use_gyro_ = false;
  int t_ = 0;                             ///< input frames taken
  std::vector<Eigen::Quaternionf> tilt_;  ///< per site
  bool calibrated_ = false, exact_next_ = false;
  std::vector<Eigen::Vector3f> raw_;  ///< uncalibrated input before calibration, window-long

  int clip_ = -1, frame_ = -1;
  StartRule start_;
  std::vector<int> best_since_onset_;  ///< per motion: frames it was the best since the input's onset
  int quiet_run_ = 0;                  ///< input frames in a row below the onset level
  int astray_run_ = 0;                 ///< input frames in a row not matching the action shown (verify)
  bool astray_ = false;                ///< the input left the action shown: nothing starts until it is still
  int onset_run_ = 0;                  ///< input frames in a row at or above it (since the user's onset)
  bool onset_at_rest_ = false;         ///< the avatar was at rest when the input's onset came
};

}  // namespace mg
