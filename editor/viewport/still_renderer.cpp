#include "editor/viewport/still_renderer.h"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <QPainter>
#include <algorithm>

#include "editor/viewport/take_scene.h"

namespace mg::editor {

struct StillRenderer::Impl {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  std::unique_ptr<TakeScene> scene;
};

StillRenderer::StillRenderer(int width, int height)
    : impl_(std::make_unique<Impl>()), width_(std::max(16, width)), height_(std::max(16, height)) {
  impl_->window->SetOffScreenRendering(1);
  impl_->window->SetSize(width_, height_);
  impl_->window->SetMultiSamples(4);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(TakeScene::kBackground[0], TakeScene::kBackground[1], TakeScene::kBackground[2]);
  impl_->scene = std::make_unique<TakeScene>(impl_->renderer);
}

StillRenderer::~StillRenderer() {
  impl_->scene.reset();
  impl_->window->Finalize();
}

std::vector<QImage> StillRenderer::stills(const Skeleton& skeleton, const Motion& motion,
                                          const std::vector<int>& frames) {
  impl_->scene->set_motion(skeleton, motion);
  std::vector<QImage> out;
  ok_ = true;
  for (int f : frames) {
    impl_->scene->set_frame(std::clamp(f, 0, std::max(0, motion.frames - 1)));
    impl_->window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(impl_->window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();
    grab->Update();
    vtkImageData* image = grab->GetOutput();
    int dims[3] = {0, 0, 0};
    image->GetDimensions(dims);
    auto* pixels = static_cast<const unsigned char*>(image->GetScalarPointer());
    if (!pixels || dims[0] <= 0 || dims[1] <= 0) {
      ok_ = false;
      out.emplace_back();
      continue;
    }
    // VTK's rows run bottom to top.
    QImage still(dims[0], dims[1], QImage::Format_RGB888);
    for (int y = 0; y < dims[1]; ++y)
      std::copy_n(pixels + static_cast<std::size_t>(dims[1] - 1 - y) * static_cast<std::size_t>(dims[0]) * 3,
                  static_cast<std::size_t>(dims[0]) * 3, still.scanLine(y));
    out.push_back(std::move(still));
  }
  return out;
}

QImage StillRenderer::strip(const Skeleton& skeleton, const Motion& motion, const std::vector<int>& frames,
                            const std::vector<QString>& captions) {
  const std::vector<QImage> images = stills(skeleton, motion, frames);
  constexpr int kCaption = 20, kGap = 4;
  QImage out(static_cast<int>(images.size()) * (width_ + kGap) - kGap, height_ + kCaption, QImage::Format_RGB32);
  out.fill(QColor(248, 248, 251));
  QPainter p(&out);
  QFont font = p.font();
  font.setPixelSize(12);
  p.setFont(font);
  for (std::size_t i = 0; i < images.size(); ++i) {
    const int x = static_cast<int>(i) * (width_ + kGap);
    if (!images[i].isNull()) p.drawImage(QPoint(x, 0), images[i]);
    p.setPen(QColor(40, 42, 50));
    p.drawText(QRect(x, height_, width_, kCaption), Qt::AlignCenter, i < captions.size() ? captions[i] : QString());
  }
  return out;
}

}  // namespace mg::editor
