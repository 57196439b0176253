#include "editor/viewport/take_scene.h"

#include <cmath>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGlyph3D.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>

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

void TakeScene::clear() {
  for (auto& a : actors_) renderer_->RemoveActor(a);
  actors_.clear();
  joint_positions_.clear();
  marker_positions_.clear();
  bones_.clear();
  frames_ = frame_ = joints_ = markers_ = 0;
}

void TakeScene::set_take(const Take& take) {
  clear();
  frames_ = std::max(take.frames(), 1);
  bool any = false;
  auto grow = [&](const Eigen::Vector3d& p) {
    if (std::isnan(p.x())) return;
    lo_ = any ? lo_.cwiseMin(p) : p;
    hi_ = any ? hi_.cwiseMax(p) : p;
    any = true;
  };
  if (take.skeleton && take.motion && take.motion->frames > 0) {
    joints_ = take.skeleton->size();
    joint_positions_ = world_positions(*take.skeleton, *take.motion);
    for (const auto& p : joint_positions_) grow(p);
    for (int j = 0; j < joints_; ++j) {
      const int parent = take.skeleton->joints[static_cast<std::size_t>(j)].parent;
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
  if (take.markers && take.markers->frames > 0) {
    markers_ = take.markers->markers();
    marker_positions_ = take.markers->positions;
    for (const auto& p : marker_positions_) grow(p);
    marker_points_ = vtkSmartPointer<vtkPoints>::New();
    marker_poly_ = vtkSmartPointer<vtkPolyData>::New();
    marker_poly_->SetPoints(marker_points_);
    actors_.push_back(spheres_at(marker_poly_, 0.014, 0.30, 0.80, 0.95));
  }
  for (auto& a : actors_) renderer_->AddActor(a);
  set_frame(0);
  reset_camera();
}

void TakeScene::set_frame(int frame) {
  if (frames_ == 0) return;
  frame_ = std::clamp(frame, 0, frames_ - 1);
  if (joints_ > 0) {
    const auto f = static_cast<std::size_t>(std::min(frame_, static_cast<int>(joint_positions_.size() / static_cast<std::size_t>(joints_)) - 1));
    for (int j = 0; j < joints_; ++j) {
      const Eigen::Vector3d& p = joint_positions_[f * static_cast<std::size_t>(joints_) + static_cast<std::size_t>(j)];
      joint_points_->SetPoint(j, p.x(), p.y(), p.z());
    }
    joint_points_->Modified();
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
