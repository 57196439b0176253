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
// Labels are the graph's: a frame belongs to the action label that covers it; unlabelled frames
// (the still starts and ends of takes) and ring frames are rest. With no labels, each take is
// its own motion.
#include <array>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "core/runtime/local_search.h"

namespace mg {

struct MatchParams {
  double window_s = 0.4;     ///< input window matched
  double horizon_s = 6.0;    ///< how far into a destination chain a match may lie
  double threshold = 0.5;    ///< on d = mean squared difference per frame and site, g^2 (+ gyro term)
  double margin = 0.8;       ///< best label's d must be below margin x the next label's
  /// Novelty gate: d must also be below fit x the variance of the matched database window (the
  /// part of the recorded motion the user's window leaves unexplained; 0: off). A motion the
  /// database does not hold can come close in absolute terms to the start of one it does, but
  /// rarely explains most of its variance.
  double fit = 0;
  /// Consistency at rest: since the input's onset, the best motion must have been the best in at
  /// least this fraction of the frames (0: off). A repetition of a known motion is closest to
  /// that motion from its first frames on; an unknown one drifts between the motions whose
  /// starts it resembles.
  double stability = 0.4;
  /// Phase at rest (s; 0: off): a motion started from rest begins where the recorded motion
  /// begins. The matched frame's time since its recorded motion's onset (since_motion_onset) must
  /// lie within phase_s of the user's time since onset stretched by one of the tempi (between the
  /// slowest and the fastest): a window that matches the middle of a recorded motion is not its start.
  double phase_s = 0.5;
  /// At rest a motion starts only within this long of the input's onset (s; 0: no limit): an
  /// activity that went on this long without looking like the start of a known motion is not one.
  double start_within_s = 3.0;
  /// At rest a motion starts only this long after the input's onset (s; 0: at once): a commit
  /// delay that waits for the evidence to part motions whose starts look alike, at that cost in
  /// lag. The `hold` streak counts during the delay, so a motion confident by then starts at once.
  double start_after_s = 0;
  int hold = 10;             ///< consecutive frames the same label must win
  /// Evidence (0: off): at rest a label that has won for at least `hold_min` frames in a row
  /// starts before `hold` once the sum over those frames of ln(rival's d / its d) reaches this.
  /// A clear win is then taken at once and only a narrow one waits the full hold (with the
  /// margin 0.8 each confident frame adds at least ln 1.25 = 0.22, so 3 is about 13 frames of
  /// the narrowest wins: the rule never delays a start).
  double evidence = 0;
  int hold_min = 4;          ///< the least frames a label must win when `evidence` starts it
  bool interrupt = true;     ///< another motion winning clearly cuts the playing one short
  int hold_interrupt = 6;    ///< ... for this many consecutive frames
  /// > 0: the interrupting motion must beat the shown one where it is shown (the best match
  /// within this many seconds of the frame on screen); 0: beat the shown motion's best anywhere.
  double track_window_s = 0;
  double still_g = 0.03;     ///< input window still: RMS deviation from its mean below this, g
  double onset_g = 0.05;     ///< a motion may start only when the input window's RMS deviation reaches this, g
  double still_s = 0.25;     ///< input below the onset level this long ends an action
  bool align_gravity = false; ///< calibrate tilt on the first still input window
  /// Weight of angular-rate differences, g^2 per (rad/s)^2, when both sides have gyroscopes
  /// (0: accelerations only).
  double gyro_weight = 0.05;
  /// Tempi the database is matched at (1: as recorded; 1.25: the user 25 % faster); a frame's
  /// distance is the least over them.
  std::vector<double> tempi{0.8, 1.0, 1.25};
  /// Labels of filler motions (other gestures of the performer's, recorded so that the search
  /// knows them): their frames are rivals like rest's, never started, interrupting or played on
  /// the way back to rest. Each must be a label of the database, and not every label may be one.
  std::vector<std::string> fillers;
};

class MatchSearch final : public LocalSearch {
 public:
  MatchSearch(const MotionGraph& graph, const Database& db, MatchParams params = {});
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
  const Eigen::Quaternionf& calibration(int site) const { return tilt_[static_cast<std::size_t>(site)]; }
  const MatchParams& params() const { return params_; }
  /// The motion class a database frame belongs to (-1: rest), as the search counts them.
  int motion_of(int frame) const { return frame < 0 || frame >= db_.frames ? -1 : frame_label_[static_cast<std::size_t>(frame)]; }
  /// Fraction of the frames since the input's onset in which `motion` was the best (0 while the
  /// input is below the onset level): what `stability` is compared with.
  double best_share(int motion) const;
  /// Seconds from the onset of the recorded motion a database frame belongs to (negative below
  /// the onset level: the time to the next onset in its take): what `phase_s` compares with the
  /// user's time since onset. An onset is where the window reaches the onset level, the same rule
  /// as the input's, so each repetition of a take has its own.
  double since_motion_onset(int frame) const { return since_onset_[static_cast<std::size_t>(frame)]; }

 private:
  struct Best {
    double d = std::numeric_limits<double>::infinity();
    int way = -1, frame = -1;
  };
  int clip_leaving(int node) const { return node < 0 ? -1 : clip_out_[static_cast<std::size_t>(node)]; }
  int clip_at(int node, int frame) const;
  bool same_take(int a, int b) const;  ///< clip of the chain from node that holds frame
  void update_distances();
  void store_input(int slot);  ///< copies history slot into hist_
  struct Candidate {
    int frame, way;
  };
  const std::vector<Candidate>& candidates(int node) const;
  mutable std::unordered_map<int, std::vector<Candidate>> candidates_;
  double input_rms() const;  ///< RMS deviation of the input window from its mean, worst site, g
  void enter(int clip, int frame);
  void play_from_start();  ///< the first ring's gateway, else the first clip
  int way_to_rest(int node) const;
  int continue_way(int node) const;
  bool shows_filler(int clip) const;  ///< the clip holds a frame of a filler motion

  const MotionGraph& g_;
  const Database& db_;
  MatchParams params_;
  int W_ = 1, H_ = 1, S_ = 1, still_frames_ = 1;
  std::vector<std::vector<int>> ways_;
  std::vector<int> clip_out_;
  std::vector<int> frame_label_;  ///< per database frame: motion class, -1 rest
  std::vector<int> frame_take_;
  std::vector<std::uint8_t> moving_;  ///< per database frame: its window is not still
  std::vector<std::uint8_t> filler_;  ///< per database frame: a filler motion's
  /// per database frame: variance of its window about the window's mean (the units of d),
  /// accelerations only and with the weighted rates
  std::vector<float> variance_acc_, variance_full_;
  int classes_ = 0;
  int ring_node_ = -1;            ///< gateway of the first default ring (its exits reach every motion)
  std::vector<int> take_first_;   ///< per database frame: first frame of its take
  std::vector<float> since_onset_;  ///< per database frame: since_motion_onset
  struct Tempo {
    double rate = 1;
    int frames = 0;
    std::vector<Eigen::Vector3f> acc_v, gyro;  ///< construction only
    std::vector<float> acc;     ///< frames x (3 x sites): accelerations
    std::vector<float> full;    ///< frames x (6 x sites): accelerations, then sqrt(gyro_weight) x rates (gyro databases)
    std::vector<int> first;     ///< per copy frame: first copy frame of its take
    std::vector<int> of_frame;  ///< per database frame: its copy frame
    std::vector<double> diag;   ///< running window sums, slot (k - t) mod frames
    int base = 0;               ///< (-t) mod frames for the newest input t
  };
  std::vector<Tempo> tempi_;     ///< the database's signals at each tempo
  double slow_tempo_ = 1, fast_tempo_ = 1;  ///< the least and greatest of params_.tempi
  std::vector<Eigen::Vector3f> history_;  ///< last W + 1 input frames (calibrated), ring buffer
  std::vector<Eigen::Vector3f> history_gyro_;  ///< their angular rates, rad/s
  std::vector<float> hist_;                    ///< the same as one float row per slot (store_input)
  bool db_gyro_ = false, use_gyro_ = false;
  int t_ = 0;                     ///< input frames taken
  std::vector<Eigen::Vector3f> rest_gravity_;  ///< database, per site
  std::vector<Eigen::Quaternionf> tilt_;        ///< per site
  bool calibrated_ = false, exact_next_ = false;
  std::vector<Eigen::Vector3f> raw_;  ///< uncalibrated input before calibration, window-long

  int clip_ = -1, frame_ = -1;
  int candidate_ = -1, streak_ = 0;
  double evidence_ = 0;  ///< sum of ln(rival / d) over the streak
  std::vector<int> best_since_onset_;  ///< per motion: frames it was the best since the input's onset
  int quiet_run_ = 0;  ///< input frames in a row below the onset level
  int onset_run_ = 0;  ///< input frames in a row at or above it (since the user's onset)
  bool onset_at_rest_ = false;  ///< the avatar was at rest when the input's onset came
};

}  // namespace mg
