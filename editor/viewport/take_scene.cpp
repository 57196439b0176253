#include "editor/viewport/take_scene.h"

#include <cmath>

#include <vtkActor.h>
#include <vtkArrowSource.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCubeSource.h>
#include <vtkGlyph3D.h>
#include <vtkMatrix4x4.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

#include "core/base/index.h"

namespace mg::editor {
namespace {

vtkSmartPointer<vtkActor> make_actor(vtkAlgorithmOutput* port, double r, double g, double b) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(port);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  return actor;
}

vtkSmartPointer<vtkActor> spheres_at(vtkPolyData* points, double radius, double r, double g, double b) {
  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(14);
  sphere->SetPhiResolution(10);
  vtkNew<vtkGlyph3D> glyph;
  glyph->SetInputData(points);
  glyph->SetSourceConnection(sphere->GetOutputPort());
  glyph->ScalingOff();
  glyph->OrientOff();
  return make_actor(glyph->GetOutputPort(), r, g, b);
}

}  // namespace

TakeScene::TakeScene(vtkRenderer* renderer) : renderer_(renderer) {
  renderer_->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  build_grid();
}

TakeScene::~TakeScene() { clear(); }

void TakeScene::build_grid() {
  // 10 m x 10 m floor, a line every 0.5 m, on y = 0.
  vtkNew<vtkPoints> pts;
  vtkNew<vtkCellArray> lines;
  const double half = 5.0, step = 0.5;
  for (double v = -half; v <= half + 1e-9; v += step) {
    const vtkIdType a = pts->InsertNextPoint(v, 0, -half), b = pts->InsertNextPoint(v, 0, half);
    const vtkIdType c = pts->InsertNextPoint(-half, 0, v), d = pts->InsertNextPoint(half, 0, v);
    const vtkIdType l1[2] = {a, b}, l2[2] = {c, d};
    lines->InsertNextCell(2, l1);
    lines->InsertNextCell(2, l2);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  grid_ = vtkSmartPointer<vtkActor>::New();
  grid_->SetMapper(mapper);
  grid_->GetProperty()->SetColor(0.42, 0.44, 0.48);
  grid_->GetProperty()->LightingOff();
  renderer_->AddActor(grid_);
}

// Tubes along `bones` and spheres at the points, in colour c, into `out`.
void TakeScene::add_figure(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::pair<int, int>>& bones,
                           const double* c, double opacity, std::vector<vtkSmartPointer<vtkActor>>& out) {
  vtkNew<vtkPoints> points;
  for (const auto& p : pts) points->InsertNextPoint(p.x(), p.y(), p.z());
  vtkNew<vtkCellArray> lines;
  for (const auto& [u, v] : bones) {
    if (u < 0 || v < 0 || u >= static_cast<int>(pts.size()) || v >= static_cast<int>(pts.size())) continue;
    const vtkIdType ids[2] = {u, v};
    lines->InsertNextCell(2, ids);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetLines(lines);
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(poly);
  tubes->SetRadius(0.012);
  tubes->SetNumberOfSides(8);
  out.push_back(make_actor(tubes->GetOutputPort(), c[0], c[1], c[2]));
  out.push_back(spheres_at(poly, 0.022, c[0], c[1], c[2]));
  for (auto& a : {out[out.size() - 2], out.back()}) a->GetProperty()->SetOpacity(opacity);
  for (auto& a : {out[out.size() - 2], out.back()}) renderer_->AddActor(a);
}

void TakeScene::set_overlay(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                            const std::vector<std::pair<int, int>>& bones) {
  clear_overlay();
  add_figure(a, bones, kOverlayA, 1.0, overlay_actors_);
  add_figure(b, bones, kOverlayB, 1.0, overlay_actors_);
  for (auto& act : actors_) act->SetVisibility(false);
  for (auto& act : sensor_actors_) act->SetVisibility(false);
}

void TakeScene::set_ghosts(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                           const std::vector<std::pair<int, int>>& bones) {
  clear_ghosts();
  ghost_points_[0] = a;
  ghost_points_[1] = b;
  add_figure(a, bones, kOverlayA, kGhostOpacity, ghost_actors_);
  add_figure(b, bones, kOverlayB, kGhostOpacity, ghost_actors_);
}

void TakeScene::clear_ghosts() {
  for (auto& a : ghost_actors_) renderer_->RemoveActor(a);
  ghost_actors_.clear();
  ghost_points_[0].clear();
  ghost_points_[1].clear();
}

void TakeScene::clear_overlay() {
  for (auto& a : overlay_actors_) renderer_->RemoveActor(a);
  overlay_actors_.clear();
  for (auto& act : actors_) act->SetVisibility(true);
  for (auto& act : sensor_actors_) act->SetVisibility(true);
}

void TakeScene::clear() {
  clear_overlay();
  clear_ghosts();
  for (auto& a : actors_) renderer_->RemoveActor(a);
  actors_.clear();
  for (auto& a : sensor_actors_) renderer_->RemoveActor(a);
  sensor_actors_.clear();
  sensors_.clear();
  arrows_.clear();
  joint_rotations_.clear();
  joint_positions_.clear();
  marker_positions_.clear();
  bones_.clear();
  frames_ = frame_ = joints_ = markers_ = 0;
  frame_rate_ = 1.0;
  posed_ = false;
}

void TakeScene::set_take(const Take& take) {
  clear();
  frames_ = std::max(take.frames(), 1);
  frame_rate_ = take.rate_hz() > 0 ? take.rate_hz() : 1.0;
  if (take.skeleton && take.motion && take.motion->frames > 0) add_motion(*take.skeleton, *take.motion);
  if (take.markers && take.markers->frames > 0) {
    markers_ = take.markers->markers();
    marker_positions_ = take.markers->positions;
    marker_points_ = vtkSmartPointer<vtkPoints>::New();
    marker_poly_ = vtkSmartPointer<vtkPolyData>::New();
    marker_poly_->SetPoints(marker_points_);
    actors_.push_back(spheres_at(marker_poly_, 0.014, 0.30, 0.80, 0.95));
  }
  show_actors();
}

void TakeScene::set_motion(const Skeleton& skeleton, const Motion& motion) {
  clear();
  frames_ = std::max(motion.frames, 1);
  frame_rate_ = motion.rate_hz > 0 ? motion.rate_hz : 1.0;
  if (motion.frames > 0) add_motion(skeleton, motion);
  show_actors();
}

void TakeScene::set_pose(const Skeleton& skeleton, const WorldPose& pose) {
  if (pose.positions.size() != static_cast<std::size_t>(skeleton.size()) ||
      pose.rotations.size() != pose.positions.size())
    return;
  if (!posed_ || joints_ != skeleton.size() || markers_ != 0) {
    clear();
    frames_ = 1;
    add_skeleton(skeleton);
    joint_positions_ = pose.positions;
    joint_rotations_ = pose.rotations;
    show_actors();
    posed_ = true;
    return;
  }
  joint_positions_ = pose.positions;  // the same figure in a new pose: only its points move
  joint_rotations_ = pose.rotations;
  set_frame(0);
}

void TakeScene::add_motion(const Skeleton& skeleton, const Motion& motion) {
  add_skeleton(skeleton);
  joint_positions_.reserve(static_cast<std::size_t>(motion.frames) * static_cast<std::size_t>(joints_));
  joint_rotations_.reserve(joint_positions_.capacity());
  for (int f = 0; f < motion.frames; ++f) {
    const WorldPose pose = forward_kinematics(skeleton, motion, f);
    joint_positions_.insert(joint_positions_.end(), pose.positions.begin(), pose.positions.end());
    joint_rotations_.insert(joint_rotations_.end(), pose.rotations.begin(), pose.rotations.end());
  }
}

void TakeScene::add_skeleton(const Skeleton& skeleton) {
  joints_ = skeleton.size();
  for (int j = 0; j < joints_; ++j) {
    const int parent = skeleton.joints[ix(j)].parent;
    if (parent >= 0) bones_.emplace_back(parent, j);
  }
  joint_points_ = vtkSmartPointer<vtkPoints>::New();
  joint_points_->SetNumberOfPoints(joints_);
  vtkNew<vtkCellArray> lines;
  for (const auto& [a, b] : bones_) {
    const vtkIdType ids[2] = {a, b};
    lines->InsertNextCell(2, ids);
  }
  skeleton_poly_ = vtkSmartPointer<vtkPolyData>::New();
  skeleton_poly_->SetPoints(joint_points_);
  skeleton_poly_->SetLines(lines);
  vtkNew<vtkTubeFilter> tubes;
  tubes->SetInputData(skeleton_poly_);
  tubes->SetRadius(0.015);
  tubes->SetNumberOfSides(10);
  tubes->CappingOn();
  actors_.push_back(make_actor(tubes->GetOutputPort(), 0.86, 0.86, 0.80));
  actors_.push_back(spheres_at(skeleton_poly_, 0.025, 1.0, 0.58, 0.18));
}

void TakeScene::show_actors() {
  // The camera frames everything the figure and the markers ever reach.
  bool any = false;
  lo_ = hi_ = Eigen::Vector3d::Zero();
  auto grow = [&](const Eigen::Vector3d& p) {
    if (std::isnan(p.x())) return;
    lo_ = any ? lo_.cwiseMin(p) : p;
    hi_ = any ? hi_.cwiseMax(p) : p;
    any = true;
  };
  for (const auto& p : joint_positions_) grow(p);
  for (const auto& p : marker_positions_) grow(p);
  for (auto& a : actors_) renderer_->AddActor(a);
  set_frame(0);
  reset_camera();
}

void TakeScene::set_frame(int frame) {
  if (frames_ == 0) return;
  frame_ = std::clamp(frame, 0, frames_ - 1);
  if (joints_ > 0) {
    const auto f = static_cast<std::size_t>(
        std::min(frame_, static_cast<int>(joint_positions_.size() / static_cast<std::size_t>(joints_)) - 1));
    for (int j = 0; j < joints_; ++j) {
      const Eigen::Vector3d& p = joint_positions_[f * static_cast<std::size_t>(joints_) + static_cast<std::size_t>(j)];
      joint_points_->SetPoint(j, p.x(), p.y(), p.z());
    }
    joint_points_->Modified();
  }
  arrows_.clear();
  for (std::size_t i = 0; i < sensors_.size() && joints_ > 0; ++i) {
    const SceneSensor& s = sensors_[i];
    const auto idx =
        static_cast<std::size_t>(frame_) * static_cast<std::size_t>(joints_) + static_cast<std::size_t>(s.joint);
    if (idx >= joint_rotations_.size()) continue;
    const Eigen::Vector3d at = joint_positions_[idx];
    const Eigen::Quaterniond sensor_rot = joint_rotations_[idx] * s.orientation;
    // The sample measured at this frame's time on the sensor's own clock (nearest sample).
    const double t_sensor = (frame_ / frame_rate_ - s.offset_s) / s.rate_ratio;
    const auto& ts = s.stream.times_s;
    const auto it = std::lower_bound(ts.begin(), ts.end(), t_sensor);
    std::size_t k =
        static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - ts.begin(), static_cast<std::ptrdiff_t>(ts.size()) - 1));
    if (k > 0 && std::abs(ts[k - 1] - t_sensor) < std::abs(ts[k] - t_sensor)) --k;
    const Eigen::Vector3d force = sensor_rot * s.stream.acc_g[k];
    const Eigen::Vector3d tip = at + 0.1 * force;
    arrows_.emplace_back(at, tip);
    // Box: at the joint, turned with the sensor.
    vtkNew<vtkMatrix4x4> mb;
    const Eigen::Matrix3d r = sensor_rot.toRotationMatrix();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) mb->SetElement(a, b, r(a, b));
      mb->SetElement(a, 3, at[a]);
    }
    sensor_actors_[2 * i]->SetUserMatrix(mb);
    // Arrow: VTK's arrow runs along +X from 0 to 1; turn X onto the force and scale to its length.
    const double len = std::max(1e-6, (tip - at).norm());
    const Eigen::Matrix3d turn =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), force.normalized()).toRotationMatrix() * len;
    vtkNew<vtkMatrix4x4> ma;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) ma->SetElement(a, b, turn(a, b));
      ma->SetElement(a, 3, at[a]);
    }
    sensor_actors_[2 * i + 1]->SetUserMatrix(ma);
  }
  if (markers_ > 0) {
    // Gaps are left out of this frame's points.
    marker_points_->Reset();
    const auto base = static_cast<std::size_t>(frame_) * static_cast<std::size_t>(markers_);
    for (int m = 0; m < markers_; ++m) {
      const Eigen::Vector3d& p = marker_positions_[base + static_cast<std::size_t>(m)];
      if (!std::isnan(p.x())) marker_points_->InsertNextPoint(p.x(), p.y(), p.z());
    }
    marker_points_->Modified();
    marker_poly_->Modified();
  }
}

void TakeScene::set_sensors(std::vector<SceneSensor> sensors) {
  for (auto& a : sensor_actors_) renderer_->RemoveActor(a);
  sensor_actors_.clear();
  sensors_.clear();
  for (auto& s : sensors)
    if (s.joint >= 0 && s.joint < joints_ && s.stream.samples() > 1) sensors_.push_back(std::move(s));
  for (std::size_t i = 0; i < sensors_.size(); ++i) {
    vtkNew<vtkCubeSource> box;
    box->SetXLength(0.07);
    box->SetYLength(0.035);
    box->SetZLength(0.05);
    vtkNew<vtkArrowSource> arrow;
    arrow->SetShaftRadius(0.04);
    arrow->SetTipRadius(0.1);
    arrow->SetTipLength(0.25);
    sensor_actors_.push_back(make_actor(box->GetOutputPort(), 0.35, 0.55, 1.0));
    sensor_actors_.push_back(make_actor(arrow->GetOutputPort(), 0.95, 0.25, 0.45));
  }
  for (auto& a : sensor_actors_) renderer_->AddActor(a);
  set_frame(frame_);
}

std::vector<Eigen::Vector3d> TakeScene::visible_points() const {
  std::vector<Eigen::Vector3d> out;
  for (int j = 0; j < joints_; ++j) {
    double p[3];
    joint_points_->GetPoint(j, p);
    out.emplace_back(p[0], p[1], p[2]);
  }
  if (markers_ > 0)
    for (vtkIdType i = 0; i < marker_points_->GetNumberOfPoints(); ++i) {
      double p[3];
      marker_points_->GetPoint(i, p);
      out.emplace_back(p[0], p[1], p[2]);
    }
  return out;
}

void TakeScene::reset_camera() {
  vtkCamera* cam = renderer_->GetActiveCamera();
  Eigen::Vector3d lo = lo_, hi = hi_;
  if (frames_ == 0 || (hi - lo).norm() < 1e-6) {
    lo = Eigen::Vector3d(-0.5, 0, -0.5);
    hi = Eigen::Vector3d(0.5, 1.8, 0.5);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  // Look from the front-right and a little above, the way a supervisor stands at the volume;
  // ResetCamera keeps that direction and moves back until the whole take fits.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.45, 0.25, 1.0).normalized();
  cam->SetFocalPoint(centre.x(), centre.y(), centre.z());
  cam->SetPosition(centre.x() + dir.x(), centre.y() + dir.y(), centre.z() + dir.z());
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(30);
  double bounds[6] = {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
  renderer_->ResetCamera(bounds);
  renderer_->ResetCameraClippingRange();
}

}  // namespace mg::editor
