#pragma once
// The 3-D viewport: a QOpenGLWidget that hosts a vtkGenericOpenGLRenderWindow. VTK renders
// only inside paintGL into its own framebuffer, which is then blitted into the widget's.
// Mouse input goes to a trackball-camera interactor; VTK's one-key commands are swallowed so
// that keyboard shortcuts stay with Qt.
#include <QOpenGLWidget>
#include <QPointF>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;

namespace mg::editor {

class VtkViewport : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkViewport(QWidget* parent = nullptr);
  ~VtkViewport() override;

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* render_window() const;
  /// Widget pixel (origin top-left, logical pixels) where a world point is drawn.
  QPointF project(double x, double y, double z) const;
  /// Empty until the GL context was created; then "OpenGL x.y (renderer)" or an error text.
  QString gl_info() const { return gl_info_; }
  bool gl_ok() const { return gl_ok_; }
  /// Frames rendered so far (for frame-rate figures).
  long paints() const { return paints_; }

 signals:
  void gl_failed(const QString& message);
  /// A left click that did not move the camera (pressed and released within a few pixels).
  void clicked(const QPointF& at);

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  void forward_mouse(QMouseEvent* e, unsigned long vtk_event);
  void release_graphics();
  static void on_window_event(vtkObject* caller, unsigned long id, void* client, void* call);

  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  bool painting_ = false;
  bool gl_ok_ = false;
  QString gl_info_;
  int wheel_accumulator_ = 0;
  QPointF press_at_;
  long paints_ = 0;
};

}  // namespace mg::editor
