#pragma once
// The 3D view's interaction level: while the playhead moves (scrub, play, repeated steps) or
// the camera is dragged, the point layers together draw at most a budget of points (an even
// stride through each), so one software-GL draw costs a bounded time; once nothing has moved
// for `restMs`, no moving draw was shown for as long and the view has no frame in progress
// (renders held for a step's pieces, or a draw requested and not shown), the rest level is
// drawn once: every point, up to a rest budget, so that the one draw that blocks the GUI
// thread at rest stays short too (a key pressed during it waits for it).

#include <QElapsedTimer>
#include <QObject>
#include <QPointer>
#include <cstddef>
#include <functional>
#include <vector>

class QTimer;
class vtkObject;

namespace s4d::ui {

class PointCloudLayer;
class ViewportWidget;

struct InteractionDetailOptions {
  std::size_t pointBudget = 150'000;    // points drawn in all while moving, at most
  std::size_t minPointBudget = 20'000;  // the adaptive budget starts here, never goes below
  // Each moving draw is timed (render start until shown); the budget follows so that one
  // draw takes about this long on this machine now (0: a fixed budget of pointBudget).
  double targetDrawMs = 30;
  int restMs = 150;  // still this long: back to the rest level
  // At rest the layers together draw at most this many points (0: all of them). Rest draws
  // are timed like moving ones and the rest budget follows `targetRestDrawMs`, within
  // [minRestPointBudget, restPointBudget] (targetRestDrawMs 0: a fixed restPointBudget).
  std::size_t restPointBudget = 300'000;
  std::size_t minRestPointBudget = 150'000;
  double targetRestDrawMs = 90;
};

// The moving budget before any moving draw was timed: the floor, minPointBudget (at most
// pointBudget), or pointBudget when the budget is fixed (targetDrawMs 0).
std::size_t startingBudget(const InteractionDetailOptions& options);

// The rest budget before any rest draw was timed: its floor, minRestPointBudget (at most
// restPointBudget), or restPointBudget when it is fixed (targetRestDrawMs 0) or 0 (all).
std::size_t startingRestBudget(const InteractionDetailOptions& options);

// The rest level's budget bounds as moving-budget options (for adaptedBudget).
InteractionDetailOptions restBudgetOptions(const InteractionDetailOptions& options);

// The next moving budget from the last moving draw: `drawn` points took `drawMs`. Moves
// halfway from `current` towards the budget that would have met the target, within
// [minPointBudget, pointBudget].
std::size_t adaptedBudget(const InteractionDetailOptions& options, std::size_t current,
                          std::size_t drawn, double drawMs);

// Each layer's share of `budget`, in proportion to its point count (0: draw all, when all
// layers together fit). Layers with no points get 0.
std::vector<std::size_t> interactionLimits(const std::vector<std::size_t>& pointCounts,
                                           std::size_t budget);

class InteractionDetail : public QObject {
  Q_OBJECT
 public:
  // Not a child of the viewport: the owner deletes it before its layers go.
  explicit InteractionDetail(ViewportWidget* viewport, InteractionDetailOptions options = {});
  ~InteractionDetail() override;

  // A layer thinned while moving (it must outlive this object or be removed first).
  void addLayer(PointCloudLayer* layer);
  void removeLayer(PointCloudLayer* layer);
  void setOptions(const InteractionDetailOptions& options);
  // Whether something else of the current frame is still on its way (e.g. its video
  // frame): the rest waits for it too, so no full-detail draw lands inside a step.
  void setFrameInProgress(std::function<bool()> inProgress) {
    frameInProgress_ = std::move(inProgress);
  }
  const InteractionDetailOptions& options() const { return options_; }

  // Something moved: draw the interaction level until `restMs` pass without a move.
  void moved();
  // Back to full detail now, whatever is in progress (and request a render if that changed
  // what is drawn).
  void rest();
  bool moving() const { return moving_; }
  std::size_t budget() const { return budget_; }          // the moving budget now
  double lastDrawMs() const { return lastDrawMs_; }       // the last timed moving draw (-1: none)
  std::size_t restBudget() const { return restBudget_; }  // the rest budget now (0: all)
  double lastRestDrawMs() const { return lastRestDrawMs_; }  // the last timed rest draw

 signals:
  void rested();  // the rest level is requested again after a move

 private:
  // Thins the layers to `budget` points in all (0: every point); whether what is drawn changed.
  bool applyLimits(std::size_t budget);
  std::vector<std::size_t> visibleCounts() const;  // each layer's points (0: hidden)
  void onRestTimer();                              // rests unless a frame is still in progress
  void watchCamera();
  void onCameraDragStart(vtkObject*, unsigned long, void*);
  void onCameraDragEnd(vtkObject*, unsigned long, void*);
  void onRenderStart(vtkObject*, unsigned long, void*);
  void onShown();

  QPointer<ViewportWidget> viewport_;
  InteractionDetailOptions options_;
  std::vector<PointCloudLayer*> layers_;
  std::vector<std::size_t> limitedCounts_;  // the visible counts the limits were made for
  std::function<bool()> frameInProgress_;
  QTimer* restTimer_ = nullptr;
  unsigned long startObserver_ = 0, endObserver_ = 0, renderObserver_ = 0;
  QElapsedTimer drawClock_;
  std::size_t budget_ = 0, restBudget_ = 0, timedPoints_ = 0;
  double lastDrawMs_ = -1, lastRestDrawMs_ = -1;
  bool moving_ = false, cameraDragging_ = false, timingDraw_ = false;
  bool restArmed_ = false, timingRest_ = false;  // a rest draw requested / being timed
};

}  // namespace s4d::ui
