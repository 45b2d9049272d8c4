#include "widgets/viewport/interaction_detail.h"

#include <vtkCommand.h>
#include <vtkInteractorObserver.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <QTimer>
#include <algorithm>

#include "widgets/layers/point_cloud_layer.h"
#include "widgets/viewport/viewport_widget.h"

namespace s4d::ui {

std::vector<std::size_t> interactionLimits(const std::vector<std::size_t>& pointCounts,
                                           std::size_t budget) {
  std::size_t total = 0;
  for (std::size_t n : pointCounts) total += n;
  std::vector<std::size_t> limits(pointCounts.size(), 0);
  if (total <= budget) return limits;
  for (std::size_t i = 0; i < pointCounts.size(); ++i) {
    if (pointCounts[i] == 0) continue;
    // Rounded down so the shares never add up to more than the budget; at least one point.
    const auto share =
        static_cast<std::size_t>(static_cast<double>(budget) * static_cast<double>(pointCounts[i]) /
                                 static_cast<double>(total));
    limits[i] = std::max<std::size_t>(1, share);
  }
  return limits;
}

std::size_t adaptedBudget(const InteractionDetailOptions& options, std::size_t current,
                          std::size_t drawn, double drawMs) {
  const std::size_t hi = std::max(options.pointBudget, options.minPointBudget);
  if (options.targetDrawMs <= 0) return options.pointBudget;
  if (drawn == 0 || drawMs <= 0) return std::clamp(current, options.minPointBudget, hi);
  const double ideal = static_cast<double>(drawn) * options.targetDrawMs / drawMs;
  const double next = 0.5 * (static_cast<double>(current) + ideal);  // damped: one slow draw
  return std::clamp(static_cast<std::size_t>(std::min(next, 1e12)), options.minPointBudget, hi);
}

std::size_t startingBudget(const InteractionDetailOptions& options) {
  // No moving draw timed yet: the first one (a scrub's or step's first composite) would
  // otherwise draw the whole ceiling, on software GL a stall of over 100 ms; from the floor
  // the timed draws raise the budget within a few draws where the machine is fast.
  if (options.targetDrawMs <= 0) return options.pointBudget;
  return std::min(options.minPointBudget, options.pointBudget);
}

std::size_t startingRestBudget(const InteractionDetailOptions& options) {
  // The same for the rest level: a window's first rest draws (the sequence just opened) at
  // the 300k ceiling took about 300 ms on software GL with 135k-point frames, where 150k
  // points take about 65 ms; timed rest draws raise it where the machine is faster.
  if (options.targetRestDrawMs <= 0 || options.restPointBudget == 0) return options.restPointBudget;
  return std::min(options.minRestPointBudget, options.restPointBudget);
}

InteractionDetailOptions restBudgetOptions(const InteractionDetailOptions& options) {
  InteractionDetailOptions rest = options;
  rest.pointBudget = options.restPointBudget;
  rest.minPointBudget = std::min(options.minRestPointBudget, options.restPointBudget);
  rest.targetDrawMs = options.targetRestDrawMs;
  return rest;
}

InteractionDetail::InteractionDetail(ViewportWidget* viewport, InteractionDetailOptions options)
    : viewport_(viewport), options_(options), restTimer_(new QTimer(this)) {
  restTimer_->setSingleShot(true);
  connect(restTimer_, &QTimer::timeout, this, &InteractionDetail::onRestTimer);
  budget_ = startingBudget(options_);
  restBudget_ = startingRestBudget(options_);
  watchCamera();
  if (vtkRenderWindow* window = viewport_->renderWindow())
    renderObserver_ =
        window->AddObserver(vtkCommand::StartEvent, this, &InteractionDetail::onRenderStart);
  connect(viewport_, &ViewportWidget::rendered, this, &InteractionDetail::onShown);
}

std::vector<std::size_t> InteractionDetail::visibleCounts() const {
  std::vector<std::size_t> counts;
  counts.reserve(layers_.size());
  for (const PointCloudLayer* layer : layers_)
    counts.push_back(layer->visible() ? layer->pointCount() : 0);
  return counts;
}

void InteractionDetail::onRenderStart(vtkObject*, unsigned long, void*) {
  // A layer got a new cloud or was toggled since the limits were shared out (e.g. the scene
  // map loaded while the view rested): share them out again before this draw.
  if (visibleCounts() != limitedCounts_) applyLimits(moving_ ? budget_ : restBudget_);
  if (moving_ ? timingDraw_ : !restArmed_) return;
  if (moving_) {
    timingDraw_ = true;
  } else {
    restArmed_ = false;
    timingRest_ = true;
  }
  timedPoints_ = 0;
  for (const PointCloudLayer* layer : layers_)
    if (layer->visible()) timedPoints_ += layer->drawnCount();
  drawClock_.start();
}

void InteractionDetail::onShown() {
  // rendered() also follows composites of other widgets: only the first after a draw counts.
  if (timingRest_) {
    timingRest_ = false;
    lastRestDrawMs_ = drawClock_.nsecsElapsed() * 1e-6;
    // The next rest draws as many points as this machine draws in the target time now.
    if (restBudget_ > 0)
      restBudget_ =
          adaptedBudget(restBudgetOptions(options_), restBudget_, timedPoints_, lastRestDrawMs_);
    return;
  }
  if (!timingDraw_) return;
  timingDraw_ = false;
  lastDrawMs_ = drawClock_.nsecsElapsed() * 1e-6;
  budget_ = adaptedBudget(options_, budget_, timedPoints_, lastDrawMs_);
  // Rest is counted from the last moving draw too: when a step takes longer than restMs, the
  // next step would otherwise find the full detail drawn in between (slower steps again).
  if (moving_ && !cameraDragging_) restTimer_->start(options_.restMs);
}

InteractionDetail::~InteractionDetail() {
  if (vtkRenderWindow* window = viewport_ ? viewport_->renderWindow() : nullptr)
    if (renderObserver_) window->RemoveObserver(renderObserver_);
  vtkRenderWindowInteractor* rwi = viewport_ ? viewport_->interactor() : nullptr;
  if (vtkInteractorObserver* style = rwi ? rwi->GetInteractorStyle() : nullptr) {
    if (startObserver_) style->RemoveObserver(startObserver_);
    if (endObserver_) style->RemoveObserver(endObserver_);
  }
}

void InteractionDetail::watchCamera() {
  // Orbit, pan and zoom drags are moves too: the trackball style brackets them with
  // Start/EndInteractionEvent.
  vtkRenderWindowInteractor* rwi = viewport_->interactor();
  vtkInteractorObserver* style = rwi ? rwi->GetInteractorStyle() : nullptr;
  if (!style) return;
  startObserver_ = style->AddObserver(vtkCommand::StartInteractionEvent, this,
                                      &InteractionDetail::onCameraDragStart);
  endObserver_ = style->AddObserver(vtkCommand::EndInteractionEvent, this,
                                    &InteractionDetail::onCameraDragEnd);
}

void InteractionDetail::onCameraDragStart(vtkObject*, unsigned long, void*) {
  cameraDragging_ = true;
  moved();
}

void InteractionDetail::onCameraDragEnd(vtkObject*, unsigned long, void*) {
  cameraDragging_ = false;
  moved();
}

void InteractionDetail::addLayer(PointCloudLayer* layer) {
  if (std::find(layers_.begin(), layers_.end(), layer) == layers_.end()) layers_.push_back(layer);
  applyLimits(moving_ ? budget_ : restBudget_);
}

void InteractionDetail::removeLayer(PointCloudLayer* layer) {
  layers_.erase(std::remove(layers_.begin(), layers_.end(), layer), layers_.end());
  layer->setDrawLimit(0);
  applyLimits(moving_ ? budget_ : restBudget_);
}

void InteractionDetail::setOptions(const InteractionDetailOptions& options) {
  options_ = options;
  budget_ = startingBudget(options_);
  restBudget_ = startingRestBudget(options_);
  applyLimits(moving_ ? budget_ : restBudget_);
}

void InteractionDetail::moved() {
  moving_ = true;
  restArmed_ = timingRest_ = false;
  applyLimits(budget_);
  if (cameraDragging_)
    restTimer_->stop();  // still dragging: the release starts the wait
  else
    restTimer_->start(options_.restMs);
}

void InteractionDetail::onRestTimer() {
  // A frame still being put together (renders held for its pieces, another pane's piece on
  // its way) or a moving draw not shown yet is still a move: resting now would draw that
  // frame at full detail, and under load that slow draw holds up the next step. Wait again;
  // the draw's end restarts the wait.
  const bool viewBusy = viewport_ && (viewport_->rendersHeld() || viewport_->renderPending());
  if (viewBusy || (frameInProgress_ && frameInProgress_())) {
    restTimer_->start(options_.restMs);
    return;
  }
  rest();
}

void InteractionDetail::rest() {
  restTimer_->stop();
  if (!moving_) return;
  moving_ = false;
  cameraDragging_ = false;
  timingDraw_ = false;  // a moving draw not shown yet: its time would mix in the rest one
  if (applyLimits(restBudget_) && viewport_) {
    restArmed_ = true;  // time the rest draw: the next rest budget follows it
    viewport_->requestRender();
  }
  emit rested();
}

bool InteractionDetail::applyLimits(std::size_t budget) {
  limitedCounts_ = visibleCounts();
  // Budget 0: every point (all limits 0).
  const std::vector<std::size_t> limits = budget > 0
                                              ? interactionLimits(limitedCounts_, budget)
                                              : std::vector<std::size_t>(limitedCounts_.size(), 0);
  // A hidden layer costs nothing to draw: it stays whole.
  bool changed = false;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const std::size_t before = layers_[i]->drawnCount();
    layers_[i]->setDrawLimit(limits[i]);
    changed = changed || layers_[i]->drawnCount() != before;
  }
  return changed;
}

}  // namespace s4d::ui
