#pragma once
// The 3-D viewport: a QOpenGLWindow of its own, embedded as a native child window
// (QWidget::createWindowContainer), hosting a vtkGenericOpenGLRenderWindow. VTK renders only
// inside paintGL into its own framebuffer, which is then blitted onto the window's. A native
// child is swapped on its own: the rest of the main window stays a raster backing store and
// is not composed through OpenGL on every frame, as a QOpenGLWidget would make it (which cost
// more than VTK's rendering on software GL; docs/performance.md). The child window lets mouse
// input through to this widget, which hands it to a trackball-camera interactor, and never
// takes the keyboard, so the editor's shortcuts keep working; VTK's one-key commands are
// swallowed.
#include <QImage>
#include <QPointF>
#include <QWidget>

#include <vtkNew.h>
#include <vtkSmartPointer.h>

class QOpenGLContext;
class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;

namespace mg::editor {

class VtkViewport : public QWidget {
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
  /// Asks for a new frame (drawn at the next display update; several requests make one).
  /// Hides QWidget::update: the picture is the child window's, not this widget's.
  void update();
  /// Renders the scene now and returns it (null before the window is exposed).
  QImage grabFramebuffer();
  /// The window, its viewport drawn in (QWidget::grab leaves a native child's pixels out).
  static QImage grab_with_viewport(QWidget* window, VtkViewport* viewport);

 signals:
  void gl_failed(const QString& message);
  /// A left click that did not move the camera (pressed and released within a few pixels).
  void clicked(const QPointF& at);

 protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  class Surface;
  friend class Surface;
  void initialize_gl();
  void resize_gl();
  void paint_gl();
  QOpenGLContext* context() const;
  void forward_mouse(QMouseEvent* e, unsigned long vtk_event);
  void release_graphics();
  static void on_window_event(vtkObject* caller, unsigned long id, void* client, void* call);

  Surface* surface_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
  bool painting_ = false;
  bool gl_ok_ = false;
  bool initialized_ = false;
  QString gl_info_;
  int wheel_accumulator_ = 0;
  QPointF press_at_;
  long paints_ = 0;
};

}  // namespace mg::editor
