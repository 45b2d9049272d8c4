#pragma once
// The performer's SMPL motion as an AMASS-style .npz, the layout AMASS loaders read:
//   poses (N,156) SMPL-H axis-angle: root + 21 body joints from SMPL (the first 66 values);
//                 the 30 hand joints are zero (SMPL has no fingers; its two hand joints
//                 are dropped)
//   trans (N,3) metres, betas (16,) the 10 SMPL betas then zeros, gender '<U..' scalar,
//   mocap_framerate () float64, dmpls (N,8) zeros.

#include <QString>

#include "sloper4d/studio_plugin.h"

namespace s4d::amass {

inline constexpr int kAmassPoseWidth = 156;
inline constexpr int kAmassBetas = 16;
inline constexpr int kAmassDmpls = 8;
inline constexpr int kSmplBodyValues = 66;  // root + 21 body joints, 3 values each

// Throws PluginError when the motion is empty, its arrays disagree in length, or a value is
// not finite.
void writeAmassNpz(const QString& path, const plugin::Motion& motion);

}  // namespace s4d::amass
