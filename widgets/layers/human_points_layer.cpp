#include "widgets/layers/human_points_layer.h"

#include <vtkActor.h>
#include <vtkProperty.h>

namespace s4d::ui {

HumanPointsLayer::HumanPointsLayer(vtkRenderer* renderer, QColor colour)
    : cloud_(renderer, QStringLiteral("Performer points")), colour_(colour) {
  cloud_.setColourBy(PointCloudLayer::ColourBy::Solid);
  cloud_.setSolidColour(colour_);
  cloud_.setPointSize(5.0f);
  // Drawn slightly towards the viewer so the highlight wins over the frame's own copy.
  cloud_.actor()->GetProperty()->SetRenderPointsAsSpheres(false);
}

void HumanPointsLayer::setPoints(const std::vector<Eigen::Vector3f>& points, int frame) {
  scratch_.xyz.assign(points.begin(), points.end());
  cloud_.setCloud(scratch_, frame);
}

void HumanPointsLayer::setColour(const QColor& colour) {
  colour_ = colour;
  cloud_.setSolidColour(colour);
}

}  // namespace s4d::ui
