#pragma once
// The database the motion graph is built from: every take at one common frame rate, and per
// frame the pose, the point cloud of the distance metric and the sensor frame c_t (all sensor
// sites in a fixed order), as in Cao and Kumar's (c_t, m_t) pairs.
//
// Default rate 60 Hz (DatabaseParams): the paper's capture rate and the display rate of live
// mode, above the 50 Hz of typical worn sensors and below the 100-120 Hz of optical systems, so
// sensors are never upsampled by much and the distance matrix stays a quarter of its 120 Hz size.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/base/index.h"
#include "core/database/project.h"

namespace mg {

/// Where a sensor value of the database came from.
enum class SensorSource : std::uint8_t { measured = 0, virtual_signal = 1, missing = 2 };

struct DatabaseTake {
  std::string name;
  int first = 0;  ///< first global frame
  int frames = 0;
  std::optional<Skeleton> skeleton;
  std::optional<Motion> motion;  ///< resampled to the database rate (skeletal takes)
};

struct Database {
  double rate_hz = 60.0;
  int frames = 0;
  std::vector<DatabaseTake> takes;
  std::vector<std::string> points;             ///< joints or markers of the point cloud
  std::vector<float> weights;                  ///< parallel to points
  std::vector<Eigen::Vector3f> clouds;         ///< frames * points, metres, Y up
  std::vector<std::string> sensor_sites;       ///< fixed order of the sensor frame
  std::vector<Eigen::Vector3f> sensor_frames;  ///< frames * sensor_sites, g
  std::vector<SensorSource> sensor_source;     ///< frames * sensor_sites
  /// frames * sensor_sites, rad/s in the sensor's frame, where a measured sensor has a gyroscope
  /// (zero elsewhere; virtual sensors have none).
  std::vector<Eigen::Vector3f> sensor_gyro;
  std::vector<std::uint8_t> gyro_measured;  ///< frames * sensor_sites: 1 where sensor_gyro is measured
  std::vector<Label> labels;                ///< in global frames

  int point_count() const { return static_cast<int>(points.size()); }
  int sensor_count() const { return static_cast<int>(sensor_sites.size()); }
  const Eigen::Vector3f& point(int frame, int p) const {
    return clouds[ix(frame) * points.size() + static_cast<std::size_t>(p)];
  }
  const Eigen::Vector3f& sensor(int frame, int s) const {
    return sensor_frames[ix(frame) * sensor_sites.size() + static_cast<std::size_t>(s)];
  }
  const Eigen::Vector3f& gyro(int frame, int s) const {
    return sensor_gyro[ix(frame) * sensor_sites.size() + static_cast<std::size_t>(s)];
  }
  /// Every frame of every site has a measured gyroscope.
  bool gyro_everywhere() const;
  /// Index of the take holding a global frame.
  int take_of(int frame) const;
  /// The bones between the points of take `take`'s poses: pairs (parent, child) of point
  /// indices, each point joined to its nearest ancestor in the take's skeleton that is a point
  /// too. Empty for a take without a skeleton (markers).
  std::vector<std::pair<int, int>> point_bones(int take) const;
  /// take_of for every frame, as a table (for loops over all frames).
  std::vector<int> take_per_frame() const;
  /// Per frame, the index in `names` of the label that covers it (the last in `labels` when
  /// several do), -1 where none of those names does.
  std::vector<int> label_per_frame(const std::vector<std::string>& names) const;
};

/// Builds the database from loaded takes and their project entries (same order). Sensors are
/// mapped through their stored synchronisation, low-passed (zero phase, kDefaultCutoffHz when
/// below the database Nyquist frequency) and resampled to the frame times; a site a take has no
/// sensor for gets its virtual signal when params.fill_missing_sensors, flagged as such.
/// Throws InvalidArgument when the takes share no point names or a named point is missing.
Database build_database(const std::vector<Take>& takes, const std::vector<TakeEntry>& entries,
                        const DatabaseParams& params,
                        const std::function<bool(std::size_t, std::size_t)>& progress = {});

/// Loads every take of the project and builds its database.
Database build_database(const Project& project, const std::function<bool(std::size_t, std::size_t)>& progress = {});

}  // namespace mg
