#include "amass_writer.h"

#include <cmath>

#include "npz_lite.h"

namespace s4d::amass {

void writeAmassNpz(const QString& path, const plugin::Motion& m) {
  auto fail = [&](const QString& why) {
    throw plugin::PluginError((path + ": " + why).toStdString());
  };
  const std::size_t n = m.poses.size();
  if (n == 0) fail(QStringLiteral("the motion has no frames"));
  if (m.trans.size() != n)
    fail(QStringLiteral("%1 poses but %2 translations").arg(n).arg(m.trans.size()));
  if (!(m.framerate > 0) || !std::isfinite(m.framerate))
    fail(QStringLiteral("the motion has no frame rate"));
  std::vector<double> poses(n * kAmassPoseWidth, 0.0), trans;
  trans.reserve(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < kSmplBodyValues; ++k) {
      if (!std::isfinite(m.poses[i][k]))
        fail(QStringLiteral("pose of frame %1 is not finite").arg(i));
      poses[i * kAmassPoseWidth + k] = m.poses[i][k];
    }
    for (double t : m.trans[i]) {
      if (!std::isfinite(t)) fail(QStringLiteral("translation of frame %1 is not finite").arg(i));
      trans.push_back(t);
    }
  }
  std::vector<double> betas(kAmassBetas, 0.0);
  for (std::size_t k = 0; k < m.betas.size(); ++k) betas[k] = m.betas[k];
  const std::uint64_t frames = n;
  writeNpz(
      path,
      {float64Array("poses", {frames, kAmassPoseWidth}, poses),
       float64Array("trans", {frames, 3}, trans), float64Array("betas", {kAmassBetas}, betas),
       unicodeScalar("gender", m.gender), float64Array("mocap_framerate", {}, {m.framerate}),
       float64Array("dmpls", {frames, kAmassDmpls}, std::vector<double>(n * kAmassDmpls, 0.0))});
}

}  // namespace s4d::amass
