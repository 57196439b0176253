#include "editor/viewport/vtk_viewport.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkObjectFactory.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLWindow>
#include <QPainter>
#include <QVBoxLayout>
#include <QWheelEvent>

namespace mg::editor {
namespace {

/// Trackball camera that ignores VTK's single-key commands (w, s, 3, f, p, r, e, q), so
/// editor shortcuts stay with Qt.
class QuietTrackballStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static QuietTrackballStyle* New();
  vtkTypeMacro(QuietTrackballStyle, vtkInteractorStyleTrackballCamera) void OnChar() override {}
};
vtkStandardNewMacro(QuietTrackballStyle);

}  // namespace

// The native child window the scene is drawn in; mouse input passes through it to the widget.
class VtkViewport::Surface : public QOpenGLWindow {
 public:
  explicit Surface(VtkViewport* owner) : QOpenGLWindow(QOpenGLWindow::NoPartialUpdate), owner_(owner) {
    setFlag(Qt::WindowTransparentForInput);
  }

 protected:
  void initializeGL() override { owner_->initialize_gl(); }
  void resizeGL(int, int) override { owner_->resize_gl(); }
  void paintGL() override { owner_->paint_gl(); }

 private:
  VtkViewport* owner_;
};

VtkViewport::VtkViewport(QWidget* parent) : QWidget(parent) {
  surface_ = new Surface(this);
  QWidget* container = QWidget::createWindowContainer(surface_, this);
  container->setFocusPolicy(Qt::NoFocus);  // the keyboard stays with the editor's widgets
  container->setAttribute(Qt::WA_TransparentForMouseEvents);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(container);
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetOwnContext(false);
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);  // the widget's framebuffer is not multisampled
  window_->SetReadyForRendering(false);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  window_->AddRenderer(renderer_);

  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  interactor_->SetRenderWindow(window_);
  interactor_->EnableRenderOff();  // VTK renders only inside paintGL
  vtkNew<QuietTrackballStyle> style;
  interactor_->SetInteractorStyle(style);

  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(&VtkViewport::on_window_event);
  cb->SetClientData(this);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, cb);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, cb);
  window_->AddObserver(vtkCommand::WindowFrameEvent, cb);
  interactor_->AddObserver(vtkCommand::RenderEvent, cb);

  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 200);
}

VtkViewport::~VtkViewport() {
  if (surface_->context()) {
    surface_->makeCurrent();
    release_graphics();
    surface_->doneCurrent();
  }
}

QOpenGLContext* VtkViewport::context() const { return surface_->context(); }

void VtkViewport::update() { surface_->update(); }

QImage VtkViewport::grabFramebuffer() {
  // The first frame comes with the child window's first exposure: wait a moment for it.
  QElapsedTimer clock;
  clock.start();
  while (!initialized_ && clock.elapsed() < 3000) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  if (!initialized_ || !surface_->context()) return {};
  surface_->makeCurrent();
  paint_gl();  // into the back buffer, read before any swap
  const qreal dpr = surface_->devicePixelRatio();
  const int w = static_cast<int>(surface_->width() * dpr), h = static_cast<int>(surface_->height() * dpr);
  QImage image(w, h, QImage::Format_RGBA8888);
  auto* f = context()->extraFunctions();
  f->glBindFramebuffer(GL_READ_FRAMEBUFFER, surface_->defaultFramebufferObject());
  f->glReadBuffer(GL_BACK);
  f->glPixelStorei(GL_PACK_ALIGNMENT, 4);
  f->glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.bits());
  image = image.mirrored();
  image.setDevicePixelRatio(dpr);
  return image;
}

QImage VtkViewport::grab_with_viewport(QWidget* window, VtkViewport* viewport) {
  QImage image = window->grab().toImage();
  if (!viewport || !viewport->isVisible()) return image;
  const QImage scene = viewport->grabFramebuffer();
  if (scene.isNull()) return image;
  QPainter p(&image);
  p.drawImage(QRectF(viewport->mapTo(window, QPoint(0, 0)), QSizeF(viewport->size())), scene);
  return image;
}

vtkRenderer* VtkViewport::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkViewport::render_window() const { return window_; }

void VtkViewport::on_window_event(vtkObject* /*caller*/, unsigned long id, void* client, void* call) {
  auto* self = static_cast<VtkViewport*>(client);
  QOpenGLContext* ctx = self->context();
  switch (id) {
    case vtkCommand::WindowMakeCurrentEvent:
      // Not QOpenGLWidget::makeCurrent(): that rebinds the widget's framebuffer in the middle of
      // VTK building its own, and VTK's attachments would land on Qt's framebuffer.
      if (ctx && QOpenGLContext::currentContext() != ctx) ctx->makeCurrent(self->surface_);
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(call) = ctx && QOpenGLContext::currentContext() == ctx;
      break;
    case vtkCommand::WindowFrameEvent:
    case vtkCommand::RenderEvent:
      if (!self->painting_) self->update();
      break;
    default:
      break;
  }
}

void VtkViewport::initialize_gl() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &VtkViewport::release_graphics, Qt::DirectConnection);
  initialized_ = true;
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  window_->SetMapped(1);
  window_->SetSize(w, h);
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
  const QSurfaceFormat f = context()->format();
  auto* gl = context()->functions();
  const char* renderer = reinterpret_cast<const char*>(gl->glGetString(GL_RENDERER));
  gl_info_ = QStringLiteral("OpenGL %1.%2 (%3)")
                 .arg(f.majorVersion())
                 .arg(f.minorVersion())
                 .arg(QString::fromLatin1(renderer ? renderer : "unknown renderer"));
  gl_ok_ = f.majorVersion() > 3 || (f.majorVersion() == 3 && f.minorVersion() >= 2);
  if (!gl_ok_) {
    window_->SetReadyForRendering(false);
    emit gl_failed(tr("The 3-D view needs OpenGL 3.2 or newer; this display offers %1.").arg(gl_info_));
    return;
  }
  interactor_->SetSize(w, h);
  interactor_->Initialize();
}

void VtkViewport::resize_gl() {
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  window_->SetSize(w, h);
  interactor_->UpdateSize(w, h);
}

void VtkViewport::paint_gl() {
  if (!gl_ok_) {
    auto* f = context()->functions();
    f->glClearColor(0.3f, 0.1f, 0.1f, 1.f);
    f->glClear(GL_COLOR_BUFFER_BIT);
    return;
  }
  painting_ = true;
  ++paints_;
  vtkOpenGLState* st = window_->GetState();
  st->Reset();
  st->Push();
  st->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS
  window_->Render();
  st->Pop();

  auto* f = context()->extraFunctions();
  const qreal dpr = devicePixelRatioF();
  const int w = static_cast<int>(width() * dpr), h = static_cast<int>(height() * dpr);
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, surface_->defaultFramebufferObject());
  const GLenum buffer = GL_BACK_LEFT;  // the window's own back buffer
  f->glDrawBuffers(1, &buffer);
  f->glDisable(GL_SCISSOR_TEST);
  st->vtkglDisable(GL_SCISSOR_TEST);
  const int* last = window_->GetRenderFramebuffer()->GetLastSize();
  window_->BlitDisplayFramebuffer(0, 0, 0, last[0], last[1], 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  // Opaque alpha, or Mesa blends the view with whatever lies behind the window.
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0.f, 0.f, 0.f, 1.f);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  painting_ = false;
}

void VtkViewport::release_graphics() {
  if (!window_) return;
  window_->ReleaseGraphicsResources(window_);
  window_->Finalize();
  window_->SetReadyForRendering(false);
}

void VtkViewport::forward_mouse(QMouseEvent* e, unsigned long vtk_event) {
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(
      static_cast<int>(e->position().x() * dpr), static_cast<int>(e->position().y() * dpr),
      (e->modifiers() & Qt::ControlModifier) ? 1 : 0, (e->modifiers() & Qt::ShiftModifier) ? 1 : 0);
  interactor_->InvokeEvent(vtk_event, e);
}

void VtkViewport::mousePressEvent(QMouseEvent* e) {
  switch (e->button()) {
    case Qt::LeftButton:
      press_at_ = e->position();
      forward_mouse(e, vtkCommand::LeftButtonPressEvent);
      break;
    case Qt::MiddleButton:
      forward_mouse(e, vtkCommand::MiddleButtonPressEvent);
      break;
    case Qt::RightButton:
      forward_mouse(e, vtkCommand::RightButtonPressEvent);
      break;
    default:
      break;
  }
}

void VtkViewport::mouseReleaseEvent(QMouseEvent* e) {
  switch (e->button()) {
    case Qt::LeftButton:
      forward_mouse(e, vtkCommand::LeftButtonReleaseEvent);
      if ((e->position() - press_at_).manhattanLength() < 4) emit clicked(e->position());
      break;
    case Qt::MiddleButton:
      forward_mouse(e, vtkCommand::MiddleButtonReleaseEvent);
      break;
    case Qt::RightButton:
      forward_mouse(e, vtkCommand::RightButtonReleaseEvent);
      break;
    default:
      break;
  }
}

void VtkViewport::mouseMoveEvent(QMouseEvent* e) { forward_mouse(e, vtkCommand::MouseMoveEvent); }

void VtkViewport::wheelEvent(QWheelEvent* e) {
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(static_cast<int>(e->position().x() * dpr),
                                        static_cast<int>(e->position().y() * dpr));
  wheel_accumulator_ += e->angleDelta().y();
  while (wheel_accumulator_ >= 120) {
    interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent, e);
    wheel_accumulator_ -= 120;
  }
  while (wheel_accumulator_ <= -120) {
    interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, e);
    wheel_accumulator_ += 120;
  }
  e->accept();
}

QPointF VtkViewport::project(double x, double y, double z) const {
  renderer_->SetWorldPoint(x, y, z, 1.0);
  renderer_->WorldToDisplay();
  double d[3];
  renderer_->GetDisplayPoint(d);
  const qreal dpr = devicePixelRatioF();
  const int h = static_cast<int>(height() * dpr);
  return {d[0] / dpr, (h - d[1]) / dpr};
}

}  // namespace mg::editor
