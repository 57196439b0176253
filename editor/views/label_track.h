#pragma once
// The label track under the timeline: every action label of the take shown as a named bar over
// its frames (overlapping labels stacked in lanes), with the frame on screen as a line. When
// editable, dragging over empty track proposes a new label, dragging a bar moves it, dragging
// one of its ends resizes it, and Delete, a double click or the context menu delete or rename
// the one selected. The track only proposes: the owner (LabelsController) makes the edit.
#include <QWidget>
#include <vector>

#include "core/database/take.h"

namespace mg::editor {

class LabelTrack : public QWidget {
  Q_OBJECT
 public:
  explicit LabelTrack(QWidget* parent = nullptr);

  /// Shows `labels` over a take of `frames` frames (0: no take); the selection is cleared.
  void set_take(int frames, std::vector<Label> labels, bool editable);
  /// New labels of the same take (after an edit, undo or redo); the selection stays on the
  /// label of the same name and range when there is one.
  void set_labels(std::vector<Label> labels);
  const std::vector<Label>& labels() const { return labels_; }
  void set_cursor(int frame);
  int selected() const { return selected_; }
  void select(int index);
  bool editable() const { return editable_; }

  /// Where frame `frame` lies on the track (widget x), and the frame under widget x.
  double x_of(double frame) const;
  int frame_at(double x) const;
  /// The bar of label `index` (widget coordinates).
  QRect bar(int index) const;
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override;

 signals:
  /// A range of frames [begin, end) dragged over the track, to become a label once named.
  void create_requested(int begin, int end);
  /// Label `index` moved or resized to [begin, end).
  void change_requested(int index, int begin, int end);
  void delete_requested(int index);
  void rename_requested(int index);
  /// A click on the track away from the bars: show that frame.
  void frame_clicked(int frame);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void contextMenuEvent(QContextMenuEvent* e) override;

 private:
  enum class Drag { none, create, move, begin, end };
  struct Hit {
    int label = -1;
    Drag drag = Drag::none;
  };
  Hit hit(const QPoint& at) const;
  void layout_lanes();
  int lanes() const;

  int frames_ = 0;
  std::vector<Label> labels_;
  std::vector<int> lane_;  ///< per label
  bool editable_ = false;
  int cursor_ = -1, selected_ = -1;
  Drag drag_ = Drag::none;
  int press_frame_ = 0;
  QPoint press_at_;
  Label preview_;  ///< the range being dragged
};

}  // namespace mg::editor
