#pragma once
// Shared by the editor's tests: waiting for a project take or graph read on a worker, and comparing a
// rendered widget or frame with its reviewed baseline image.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QImage>
#include <QTest>
#include <filesystem>
#include <fstream>
#include <string>

#include "editor/document/document.h"
#include "editor/main_window.h"

namespace mg::test {

/// A file's bytes (what byte-for-byte comparisons of saved projects read).
inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

/// Lets the event loop run until the take `w` is importing is shown and the project's graph
/// file is read (at most `timeout_ms`, a bound against hanging, not a measurement); false when
/// it is still loading then.
inline bool settled(const editor::MainWindow& w, int timeout_ms = 30000) {
  QElapsedTimer clock;
  clock.start();
  while (w.loading() && clock.elapsed() < timeout_ms) QTest::qWait(5);
  return !w.loading();
}

/// The same for a document alone: until its graph file is read (graph() set, or graph_error).
inline bool graph_read(const editor::Document& d, int timeout_ms = 30000) {
  QElapsedTimer clock;
  clock.start();
  while (d.graph_loading() && clock.elapsed() < timeout_ms) QTest::qWait(5);
  return !d.graph_loading();
}

/// Compares with tests/editor/baselines/NAME.png. On a mismatch or a missing baseline the actual
/// image is written to build/.../actual/NAME.png for review (and copying, once reviewed): a
/// missing baseline fails.
inline void expect_matches_baseline(const QImage& image, const QString& name) {
  const QImage actual = image.convertToFormat(QImage::Format_RGB32);
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  const QString actual_path = QStringLiteral(MG_ACTUAL_DIR "/") + name + QStringLiteral(".png");
  const QString baseline_path = QStringLiteral(MG_BASELINE_DIR "/") + name + QStringLiteral(".png");
  const QImage base = QImage(baseline_path).convertToFormat(QImage::Format_RGB32);
  if (base.isNull()) {
    actual.save(actual_path);
    FAIL() << "no baseline " << baseline_path.toStdString() << "; wrote " << actual_path.toStdString() << " for review";
  }
  if (base.size() != actual.size()) {
    actual.save(actual_path);
    FAIL() << "size " << actual.width() << "x" << actual.height() << " differs from the baseline's " << base.width()
           << "x" << base.height() << "; actual in " << actual_path.toStdString();
  }
  double sum = 0;
  int far = 0;
  for (int y = 0; y < base.height(); ++y)
    for (int x = 0; x < base.width(); ++x) {
      const QRgb a = actual.pixel(x, y), b = base.pixel(x, y);
      const int d = std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b));
      sum += d;
      far += d > 60 ? 1 : 0;
    }
  const double pixels = static_cast<double>(base.width()) * base.height();
  const double mean = sum / (3.0 * pixels), far_fraction = far / pixels;
  if (mean > 1.5 || far_fraction > 0.005) actual.save(actual_path);
  EXPECT_LE(mean, 1.5) << "mean channel difference to " << baseline_path.toStdString() << "; actual in "
                       << actual_path.toStdString();
  EXPECT_LE(far_fraction, 0.005) << "fraction of pixels far from the baseline; actual in " << actual_path.toStdString();
}

}  // namespace mg::test
