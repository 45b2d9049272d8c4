#pragma once
// Shared fixtures of the body tests.

#include "core/body/body_model.h"
#include "core/body/procedural_body.h"

namespace s4d::test {

// The default procedural model, built once per test executable.
inline const BodyModel& proceduralModel() {
  static const BodyModel model = makeProceduralBodyModel();
  return model;
}

}  // namespace s4d::test
