#pragma once
// Stills of a skeletal motion rendered off screen, for reports: a VTK render window of its own
// that is never shown (it still needs the X display, as every VTK window here), the same scene
// as the viewport's, the camera framed on the whole motion. A strip puts the stills side by
// side, each captioned under it.
#include <QImage>
#include <QString>
#include <memory>
#include <vector>

#include "core/mocap/motion.h"
#include "core/mocap/skeleton.h"

namespace mg::editor {

class StillRenderer {
 public:
  /// Each still is `width` x `height` pixels.
  StillRenderer(int width = 180, int height = 200);
  ~StillRenderer();
  StillRenderer(const StillRenderer&) = delete;
  StillRenderer& operator=(const StillRenderer&) = delete;

  /// The frames of `motion` asked for, rendered in order.
  std::vector<QImage> stills(const Skeleton& skeleton, const Motion& motion, const std::vector<int>& frames);
  /// Stills side by side with their captions under them (one caption per frame).
  QImage strip(const Skeleton& skeleton, const Motion& motion, const std::vector<int>& frames,
               const std::vector<QString>& captions);
  /// Whether the last render produced an image (false: OpenGL could not render off screen).
  bool ok() const { return ok_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  bool ok_ = true;
};

}  // namespace mg::editor
