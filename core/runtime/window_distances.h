#pragma once
// The match search's running window distances: for each input frame, d of the input's last W
// frames against the window ending at every database frame, at several tempi, kept up to date
// in O(frames x sites) per input frame. Each diagonal of the (input time, database frame) table
// is a running sum: one term added and one removed per step. So that rounding cannot drift, a
// rolling slice of 1/kExactEvery of the diagonals is summed anew at every step (each diagonal
// once every kExactEvery steps, at a cost per step that does not spike), and all of them when
// a calibration changes the stored input.
#include <algorithm>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "core/base/index.h"
#include "core/database/database.h"

namespace mg {

/// The input's last W + 1 frames as the search stores them (turned by the tilt calibration), as
/// vectors per site and as one float row per frame (accelerations, then sqrt(gyro_weight) x
/// rates), a ring buffer indexed by input time.
class InputHistory {
 public:
  InputHistory(int window, int sites, double gyro_weight);
  /// Stores input frame `t` (turned by `tilt`); at t = 0 the window before the first frame
  /// repeats it. `gyro` may be null (rates zero).
  void put(int t, const Eigen::Vector3f* acc, const Eigen::Vector3f* gyro, const std::vector<Eigen::Quaternionf>& tilt);
  /// Turns every stored frame by `tilt` (the calibration found after they came).
  void turn(const std::vector<Eigen::Quaternionf>& tilt);
  /// RMS deviation from their mean of the accelerations of the last min(t, W) frames before
  /// input time t, worst site, g (0 with fewer than two).
  double rms(int t) const;
  /// The float row of input frame u (u < 0: the first frame's slot).
  const float* row(int u) const {
    return rows_.data() + static_cast<std::size_t>(std::max(u, 0) % (W_ + 1)) * static_cast<std::size_t>(6 * S_);
  }

 private:
  void store_row(int slot);
  int W_, S_;
  float wg_;                                 ///< sqrt(gyro_weight)
  std::vector<Eigen::Vector3f> acc_, gyro_;  ///< (W + 1) x sites
  std::vector<float> rows_;                  ///< (W + 1) x (6 x sites)
};

class WindowDistances {
 public:
  /// Steps between two exact recomputations of each running sum.
  static constexpr int kExactEvery = 4096;

  /// The database's signals resampled per take at each tempo (copy frame k of a take stands for
  /// its frame k x tempo), with the rates weighted by sqrt(gyro_weight) when the database has
  /// gyroscopes everywhere.
  WindowDistances(const Database& db, int window, const std::vector<double>& tempi, double gyro_weight);
  /// Adds input frame t (already in `history`) to every running sum and sums the next rolling
  /// slice anew; `exact` sums them all anew (the first frame, a calibration).
  void update(const InputHistory& history, int t, bool use_gyro, bool exact);
  /// Sum over the window of squared differences against the window ending at database `frame`,
  /// least over the tempi (after update for input time t). Not divided by W x sites. Inline: the
  /// search calls it for every candidate frame of every step.
  double sum_at(int frame) const {
    double best = std::numeric_limits<double>::infinity();
    for (const Tempo& c : tempi_) best = std::min(best, c.sum_of_copy(c.of_frame[ix(frame)]));
    return best;
  }
  int tempi() const { return static_cast<int>(tempi_.size()); }
  /// The copy frame that stands for database `frame` at tempo `tempo`.
  int copy_of(int tempo, int frame) const { return tempi_[ix(tempo)].of_frame[ix(frame)]; }
  /// sum_at of the frame whose copy frames (copy_of, one per tempo in order) are `copies`.
  double sum_of_copies(const int* copies) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < tempi_.size(); ++c) best = std::min(best, tempi_[c].sum_of_copy(copies[c]));
    return best;
  }

 private:
  struct Tempo {
    double rate = 1;
    int frames = 0;
    /// Channel-major (channel c of copy frame k at [c x frames + k]), so that one step's update
    /// runs down each channel with consecutive frames in consecutive SIMD lanes:
    std::vector<float> acc;     ///< 3 x sites channels: accelerations
    std::vector<float> full;    ///< 6 x sites channels: accelerations, then sqrt(gyro_weight) x rates (gyro databases)
    std::vector<int> first;     ///< per copy frame: first copy frame of its take
    std::vector<int> starts;    ///< the first copy frame of each take, then `frames`
    std::vector<int> of_frame;  ///< per database frame: its copy frame
    std::vector<double> diag;   ///< running window sums, slot (k - t) mod frames
    int base = 0;               ///< (-t) mod frames for the newest input t
    int refresh = 0;            ///< the first copy frame of the next rolling slice
    /// The running sum of copy frame k: its slot after the newest input t is (k - t) mod frames.
    double sum_of_copy(int k) const {
      int slot = k + base;
      if (slot >= frames) slot -= frames;
      return diag[ix(slot)];
    }
  };
  /// Sums the diagonal of copy frame j of `c` anew (after update for input time t).
  void exact_at(Tempo& c, const InputHistory& history, const float* sig, int C, int t, int j) const;
  /// One take's copy frames [b, e) of one tempo: the running update, in blocks of frames.
  void update_take(Tempo& c, const float* sig, int C, const float* now, const float* gone, int b, int e) const;
  int W_, S_;
  std::vector<Tempo> tempi_;
};

}  // namespace mg
