#pragma once
// A live session below any GUI: the controllers of a DeviceManager, each worn at a sensor site of
// the graph's database, through a LiveRunner. The caller calls poll() in a loop (`mgtool live` on
// its main thread, the editor's Live dock on a worker thread). First it measures each
// controller's real rate from its first samples (kProbeSamples, at most probe_s), because the
// filters are set from it; then it builds the runner, makes the frames of that probe at once
// ("caught up": a backlog, not latency) and from then on the frames that are due.
//
// A controller keeps its manager slot across an unplug and replug (the slot is per identity), so
// a replugged controller feeds its site again without the session restarting; while a site has
// no samples its frames are held at the deadline with the site's last value.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/devices/device_manager.h"
#include "core/runtime/live_runner.h"

namespace mg {

/// How many samples of each controller are read before the search starts, to measure its rate.
inline constexpr std::size_t kRateProbeSamples = 64;

/// A source's sample rate: the median period of `samples` (a capture's or a live controller's
/// own, which may differ from the kind's nominal rate). `fallback` when there are too few to
/// tell; InvalidArgument naming `source` when the rate is outside what captures may have.
double measured_rate(const std::deque<ImuSample>& samples, double fallback, const std::string& source);

class LiveSession {
 public:
  struct Options {
    double probe_s = 0.5;     ///< the longest the rate probe waits for kRateProbeSamples
    bool synthesize = false;  ///< run the synthesizer (the pose shown), not only the search
    /// Per database site, how its controller is turned on it (its frame in the site's, from
    /// calibrate_mounting): every sample's acceleration and angular rate are turned by it
    /// before the search sees them. Empty, or identity for a site: as the controller reads.
    std::vector<Eigen::Quaterniond> mounting;
  };

  /// `slot_site`: the manager slot of the controller worn at each database site, one per site
  /// (InvalidArgument otherwise, naming the sites without one). Their angular rates go to the
  /// search when every one of them has a gyroscope and so has the database.
  LiveSession(const MotionGraph& graph, const Database& db, const SearchSettings& settings, DeviceManager& manager,
              const std::map<int, int>& slot_site, Options options);

  /// Reads what the controllers sent and returns the frames made: during the probe none, then
  /// the probe's frames at once, then every frame whose time is two frame periods past (a
  /// controller that sends nothing holds, it does not stop the walk). `now_s`: the manager's
  /// clock (seconds since its backend's origin).
  std::vector<LiveStep> poll(double now_s);

  bool started() const { return runner_ != nullptr; }
  /// When the probe ended (the manager's clock; valid once started): frames completed before
  /// it are the probe's backlog.
  double started_s() const { return started_s_; }
  /// From the arrival of the sample that completed `step` to `done_s` (the manager's clock), ms;
  /// NaN for a frame of the probe's backlog, made at once when the search started.
  double latency_ms(const LiveStep& step, double done_s) const;
  /// The rate measured per site (nominal until started).
  const std::vector<double>& rates() const { return rates_; }
  /// Whether any controller of the session is connected now.
  bool any_connected() const;
  /// Samples handed to the search per site.
  const std::vector<std::int64_t>& samples() const { return samples_; }
  const LiveRunner* runner() const { return runner_.get(); }

 private:
  const MotionGraph& graph_;
  const Database& db_;
  SearchSettings settings_;
  DeviceManager& manager_;
  std::map<int, int> slot_site_;
  Options options_;
  bool gyro_ = true;
  std::vector<double> rates_;
  std::vector<std::deque<ImuSample>> probe_;
  std::vector<std::int64_t> samples_;
  std::vector<DeviceSample> batch_;
  double probe_until_ = -1, started_s_ = 0;
  std::unique_ptr<LiveRunner> runner_;
  /// `s` as the search sees it: turned by its site's mounting.
  ImuSample mounted(int site, ImuSample s) const;
};

}  // namespace mg
