#pragma once
// Turns a Take into VTK actors: bones (tubes) and joints (spheres) of a skeletal motion,
// markers (spheres) of a marker set, on a ground grid. set_frame() moves them; nothing else
// is rebuilt during playback.
#include <Eigen/Core>
#include <vector>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "core/database/take.h"

class vtkActor;
class vtkPoints;
class vtkPolyData;
class vtkRenderer;

namespace mg::editor {

/// A worn sensor to draw: a small box on its joint and an arrow along the measured specific
/// force (0.1 m per g), looked up at the synchronised time of each frame.
struct SceneSensor {
  int joint = -1;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< sensor frame in the joint frame
  double offset_s = 0, rate_ratio = 1;                              ///< t_motion = rate_ratio * t_sensor + offset_s
  SensorStream stream;
};

class TakeScene {
 public:
  explicit TakeScene(vtkRenderer* renderer);
  ~TakeScene();
  TakeScene(const TakeScene&) = delete;
  TakeScene& operator=(const TakeScene&) = delete;

  /// Shows a take (replacing the previous one) and frames the camera on its whole motion.
  void set_take(const Take& take);
  /// Shows a skeletal motion that is no take (the one synthesized through the graph), the same
  /// way.
  void set_motion(const Skeleton& skeleton, const Motion& motion);
  /// Shows one pose (world positions and rotations per joint, as forward_kinematics gives).
  /// Called again with a figure of the same skeleton, only the joints move: nothing is rebuilt
  /// and the camera stays (the live mode's path, once per frame).
  void set_pose(const Skeleton& skeleton, const WorldPose& pose);
  void clear();
  /// Sensors of the take shown (replacing earlier ones); call after set_take.
  void set_sensors(std::vector<SceneSensor> sensors);
  void set_frame(int frame);
  /// Start and end (world, metres) of each sensor's arrow in the current frame.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> sensor_arrows() const { return arrows_; }
  int frames() const { return frames_; }
  int frame() const { return frame_; }
  /// Frames per second of what is shown (1 when it has no rate).
  double rate_hz() const { return frame_rate_; }

  /// Two poses drawn instead of the take (a candidate or transition: both windows' first
  /// frames, b already aligned onto a): a in cyan, b in magenta, with bones between the listed
  /// point pairs. Replaces an earlier overlay; clear_overlay() shows the take again.
  void set_overlay(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                   const std::vector<std::pair<int, int>>& bones);
  void clear_overlay();
  bool has_overlay() const { return !overlay_actors_.empty(); }
  /// The same two figures as ghosts (translucent) over whatever is shown, which stays: the two
  /// aligned windows of a transition while it plays. Replaced by the next call; cleared by
  /// clear_ghosts(), clear() and every set_take / set_motion.
  void set_ghosts(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                  const std::vector<std::pair<int, int>>& bones);
  void clear_ghosts();
  bool has_ghosts() const { return !ghost_actors_.empty(); }
  /// The points of ghost a (0) or b (1).
  const std::vector<Eigen::Vector3d>& ghost(int side) const { return ghost_points_[side == 0 ? 0 : 1]; }
  static constexpr double kGhostOpacity = 0.35;
  static constexpr double kOverlayA[3] = {0.2, 0.85, 0.95}, kOverlayB[3] = {0.95, 0.3, 0.85};

  /// World positions drawn in the current frame: joints (end sites included), then valid markers.
  std::vector<Eigen::Vector3d> visible_points() const;
  void reset_camera();

  static constexpr double kBackground[3] = {0.16, 0.17, 0.20};

 private:
  void build_grid();
  void add_skeleton(const Skeleton& skeleton);
  void add_motion(const Skeleton& skeleton, const Motion& motion);
  void show_actors();  ///< adds the actors built, shows frame 0 and frames the camera
  vtkRenderer* renderer_;
  int frames_ = 0;
  int frame_ = 0;
  double frame_rate_ = 1.0;
  int joints_ = 0;
  int markers_ = 0;
  bool posed_ = false;                             ///< showing a single pose from set_pose
  std::vector<Eigen::Vector3d> joint_positions_;   ///< frames * joints
  std::vector<Eigen::Vector3d> marker_positions_;  ///< frames * markers (NaN gaps)
  std::vector<std::pair<int, int>> bones_;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();

  vtkSmartPointer<vtkPoints> joint_points_;
  vtkSmartPointer<vtkPolyData> skeleton_poly_;
  vtkSmartPointer<vtkPoints> marker_points_;
  vtkSmartPointer<vtkPolyData> marker_poly_;
  std::vector<vtkSmartPointer<vtkActor>> actors_;
  std::vector<SceneSensor> sensors_;
  std::vector<vtkSmartPointer<vtkActor>> sensor_actors_;  ///< box and arrow per sensor
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> arrows_;
  std::vector<Eigen::Quaterniond> joint_rotations_;  ///< frames * joints (world)
  vtkSmartPointer<vtkActor> grid_;
  std::vector<vtkSmartPointer<vtkActor>> overlay_actors_, ghost_actors_;
  std::vector<Eigen::Vector3d> ghost_points_[2];
  void add_figure(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::pair<int, int>>& bones,
                  const double* colour, double opacity, std::vector<vtkSmartPointer<vtkActor>>& out);
};

}  // namespace mg::editor
