// The Cauchy scaling of the Chamfer residuals: the squared norm of the scaled residual is the
// Cauchy cost s^2 log(1 + |r|^2 / s^2), and its derivative stays finite for residuals down to
// 0 (a point a nanometre from its plane made the Jacobian infinite and the solve fail).

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>

#include "core/fit/posed_residuals.h"

namespace s4d::fit::residuals {
namespace {

using Jet1 = ceres::Jet<double, 1>;

TEST(CauchyLoss, SquaredScaledResidualIsTheCauchyCost) {
  const double s = 0.05;
  for (const double r0 : {1e-4, 0.01, 0.05, 0.3, 2.0}) {
    double r[3] = {r0, -0.5 * r0, 0.25 * r0};
    const double n2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    cauchy(r, 3, s);
    const double scaled = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    EXPECT_NEAR(scaled, s * s * std::log1p(n2 / (s * s)), 1e-12 * (1 + n2)) << r0;
  }
}

TEST(CauchyLoss, DerivativeIsFiniteAndNearOneForTinyResiduals) {
  const double s = 0.05;
  // From well above to well below the double epsilon of |r|^2 / s^2 (about 1e-16 * s^2).
  for (const double r0 : {1e-3, 1e-6, 3e-9, 1e-9, 5e-10, 2e-10, 1e-10, 1e-12, 0.0}) {
    Jet1 r[1] = {Jet1(r0, 0)};
    cauchy(r, 1, s);
    ASSERT_TRUE(std::isfinite(r[0].a)) << r0;
    ASSERT_TRUE(std::isfinite(r[0].v[0])) << r0;
    // d(scaled)/d(r) -> 1 at 0 (the cost is quadratic there).
    EXPECT_NEAR(r[0].v[0], 1.0, r0 < 1e-5 ? 1e-6 : 1e-3) << r0;
    EXPECT_NEAR(r[0].a, s * std::sqrt(std::log1p(r0 * r0 / (s * s))), 1e-9 * r0) << r0;
  }
}

}  // namespace
}  // namespace s4d::fit::residuals
