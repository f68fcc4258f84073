// Axisymmetric Young-Laplace bridges: exact solutions, the accuracy of the
// shooting, and the stability limit against an independent eigenvalue
// computation of the second variation.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/young_laplace.h>

#include <cmath>

using namespace livebridge;
using dealii::numbers::PI;

namespace
{
  double
  degrees(const double d)
  {
    return d * PI / 180.0;
  }
} // namespace

TEST(YoungLaplace, NinetyDegreesGivesTheCylinder)
{
  const double             b = 252.0;
  const YoungLaplaceBridge bridge(b, degrees(90));
  for (const double V : {2.0e6, 2.4429e7, 5.0e7})
    {
      const BridgeProfile p  = bridge.solve_for_volume(V);
      const double        R1 = std::sqrt(V / (PI * b));
      EXPECT_NEAR(p.R1, R1, 1e-9 * R1);
      EXPECT_NEAR(p.contact_radius, R1, 1e-9 * R1);
      EXPECT_NEAR(p.P, 1.0 / R1, 1e-9 / R1);
      EXPECT_NEAR(p.free_area, 2 * PI * R1 * b, 1e-9 * p.free_area);
    }
}

TEST(YoungLaplace, ZeroPressureBridgeIsACatenoid)
{
  // A catenoid r = a cosh(z/a) meets the plates z = +-b/2 at the angle
  // psi with tan(psi) = 1/sinh(b/(2a)); its midplane radius is a.
  const double             a = 100.0, b = 150.0;
  const double             psi_top = std::atan2(1.0, std::sinh(0.5 * b / a));
  const YoungLaplaceBridge bridge(b, psi_top);
  const BridgeProfile      p = bridge.solve_for_midplane_radius(a);
  EXPECT_NEAR(p.P, 0.0, 1e-10 / a);
  EXPECT_NEAR(p.contact_radius, a * std::cosh(0.5 * b / a), 1e-8 * a);
  for (std::size_t i = 0; i < p.r.size(); i += 37)
    EXPECT_NEAR(p.r[i], a * std::cosh(p.z[i] / a), 1e-8 * a);
  // Volume of the catenoid: pi a^2 (b/2 + a/2 sinh(b/a)).
  const double V = PI * a * a * (0.5 * b + 0.5 * a * std::sinh(b / a));
  EXPECT_NEAR(p.volume, V, 1e-8 * V);
}

TEST(YoungLaplace, VolumeAndContactAngleMatchTheRequest)
{
  const double b = 200.0;
  for (const double theta : {30.0, 60.0, 120.0, 150.0})
    {
      const YoungLaplaceBridge bridge(b, degrees(theta));
      const double             V = 1.5e7;
      const BridgeProfile      p = bridge.solve_for_volume(V);
      EXPECT_NEAR(p.volume, V, 1e-8 * V) << "theta = " << theta;
      EXPECT_NEAR(p.psi.back(), degrees(theta), 1e-8) << "theta = " << theta;
      EXPECT_NEAR(p.z.back(), 0.5 * b, 1e-8 * b) << "theta = " << theta;
      // Concave below 90°, convex above.
      EXPECT_EQ(p.meridional_curvature(0) < 0, theta < 90) << theta;
      // The shooting is converged in the step count: halve the step.
      const YoungLaplaceBridge fine(b, degrees(theta), 1600);
      const BridgeProfile      q = fine.solve_for_volume(V);
      EXPECT_NEAR(p.R1, q.R1, 1e-8 * q.R1) << "theta = " << theta;
      EXPECT_NEAR(p.free_area, q.free_area, 1e-8 * q.free_area);
    }
}

TEST(YoungLaplace, PlateauRayleighLimitAtNinetyDegrees)
{
  const double             b = 252.0;
  const YoungLaplaceBridge bridge(b, degrees(90));
  const StabilityLimit     limit =
    bridge.stability_limit(bridge.solve_for_volume(2.4429e7));
  EXPECT_EQ(limit.mode, "antisymmetric");
  EXPECT_NEAR(b / limit.R1, PI, 1e-4);
  EXPECT_NEAR(limit.volume, PI * b * b * b / (PI * PI), 1e-4 * limit.volume);
}

TEST(YoungLaplace, StabilityLimitAgreesWithEigenvaluesOfSecondVariation)
{
  const double b = 252.0;
  for (const double theta : {20.0, 40.0, 70.0, 90.0, 110.0, 140.0})
    {
      const YoungLaplaceBridge bridge(b, degrees(theta));
      const BridgeProfile      start = bridge.solve_for_volume(2.4429e7);
      // The starting bridge is stable in both parities...
      EXPECT_GT(bridge.lowest_eigenvalue(start, true), 0) << theta;
      EXPECT_GT(bridge.lowest_eigenvalue(start, false), 0) << theta;
      const StabilityLimit limit     = bridge.stability_limit(start);
      const bool           symmetric = limit.mode == "fold";
      // ...and at the limit found by the criterion, the lowest eigenvalue of
      // the unstable parity crosses zero: slightly fatter is stable,
      // slightly thinner unstable.
      const double        dR = 1e-3 * limit.R1;
      const BridgeProfile fatter =
        bridge.solve_for_midplane_radius(limit.R1 + dR, limit.profile);
      const BridgeProfile thinner =
        bridge.solve_for_midplane_radius(limit.R1 - dR, limit.profile);
      const double lam_fat  = bridge.lowest_eigenvalue(fatter, symmetric);
      const double lam_thin = bridge.lowest_eigenvalue(thinner, symmetric);
      EXPECT_GT(lam_fat, 0) << "theta = " << theta << " " << limit.mode;
      EXPECT_LT(lam_thin, 0) << "theta = " << theta << " " << limit.mode;
      // The other parity is still stable at the limit.
      EXPECT_GT(bridge.lowest_eigenvalue(limit.profile, !symmetric), 0)
        << "theta = " << theta;
      // Locate the eigenvalue's zero by linear interpolation: it agrees with
      // the criterion's R1 to the discretisation error of the FE check.
      const double R_zero =
        limit.R1 + dR - 2 * dR * lam_fat / (lam_fat - lam_thin);
      EXPECT_NEAR(R_zero, limit.R1, 1e-4 * limit.R1) << "theta = " << theta;
      // Strong wetting loses the symmetric mode at a fold of V; near 90°
      // the antisymmetric mode goes first (Plateau-Rayleigh at 90°).
      if (theta <= 20)
        EXPECT_EQ(limit.mode, "fold");
      if (theta >= 40)
        EXPECT_EQ(limit.mode, "antisymmetric");
      std::cout << "theta = " << theta << ": " << limit.mode
                << " limit V_min = " << limit.volume
                << " um^3, R1 = " << limit.R1
                << " um, eigenvalue zero at R1 = " << R_zero << '\n';
    }
}

// A flat bridge (b = 18 um, R1 = 657 um: C = 0.95 for R0 = 180 um) marches
// down to its Plateau-Rayleigh limit R1 = b/pi, 1/100 of where it starts.
// A strongly non-wetting bridge (150°), whose meridian bends sharply near
// the plates, reaches its limit: the eigenvalue of the unstable parity
// changes sign there. At 179° the family ends first, where the bridge has
// become the sphere of diameter b touching both plates (V = pi b^3 / 6,
// contact radius -> 0): the bridge detaches, stable to the end.
TEST(YoungLaplace, StabilityLimitOfFlatAndNonWettingBridges)
{
  const double             V0 = 4.0 / 3.0 * PI * 180.0 * 180.0 * 180.0;
  const YoungLaplaceBridge flat(18.0, degrees(90));
  const StabilityLimit limit = flat.stability_limit(flat.solve_for_volume(V0));
  EXPECT_EQ(limit.mode, "antisymmetric");
  EXPECT_NEAR(18.0 / limit.R1, PI, 1e-4);

  const YoungLaplaceBridge bridge(108.0, degrees(150));
  const StabilityLimit l = bridge.stability_limit(bridge.solve_for_volume(V0));
  ASSERT_LT(l.volume, V0);
  const bool          symmetric = l.mode == "fold";
  const double        dR        = 1e-3 * l.R1;
  const BridgeProfile fatter =
    bridge.solve_for_midplane_radius(l.R1 + dR, l.profile);
  const BridgeProfile thinner =
    bridge.solve_for_midplane_radius(l.R1 - dR, l.profile);
  EXPECT_GT(bridge.lowest_eigenvalue(fatter, symmetric), 0) << l.mode;
  EXPECT_LT(bridge.lowest_eigenvalue(thinner, symmetric), 0) << l.mode;

  for (const double b : {252.0, 36.0})
    {
      const YoungLaplaceBridge nonwetting(b, degrees(179));
      const StabilityLimit     end =
        nonwetting.stability_limit(nonwetting.solve_for_volume(V0));
      EXPECT_NEAR(end.volume, PI * b * b * b / 6, 2e-3 * end.volume)
        << "b = " << b;
      EXPECT_NEAR(end.R1, b / 2, 2e-3 * b) << "b = " << b;
      const BridgeProfile near_end =
        nonwetting.solve_for_midplane_radius(end.R1 * 1.001, end.profile);
      EXPECT_GT(nonwetting.lowest_eigenvalue(near_end, false), 0);
      EXPECT_GT(nonwetting.lowest_eigenvalue(near_end, true), 0);
    }
}
