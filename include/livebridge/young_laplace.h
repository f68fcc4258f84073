#pragma once

#include <deal.II/lac/lapack_full_matrix.h>

#include <array>
#include <string>
#include <vector>

namespace livebridge
{
  /**
   * Meridian of an axisymmetric capillary bridge between the plates
   * z = -b/2 and z = +b/2, symmetric about z = 0. Arc-length form:
   *   r' = cos psi,  z' = sin psi,  psi' = P - sin psi / r,
   * from the mid-plane (s = 0, r = R1, psi = pi/2) to the top plate
   * (s = L, z = b/2, psi = theta). P = 2H = Delta p / sigma is the
   * curvature sum; psi' > 0 is a convex meridian. Lengths in µm.
   */
  struct BridgeProfile
  {
    double R1             = 0; ///< mid-plane radius [µm]
    double P              = 0; ///< curvature sum 2H [1/µm]
    double L              = 0; ///< arc length mid-plane -> plate [µm]
    double volume         = 0; ///< whole bridge [µm^3]
    double free_area      = 0; ///< tissue-medium area [µm^2]
    double contact_radius = 0; ///< radius of the foot on each plate [µm]
    double neck_radius    = 0; ///< smallest radius over z [µm]
    /** Nodes s_i = i L / N of the upper half: r, z, psi. */
    std::vector<double> r, z, psi;

    /** Meridional curvature psi' at node i [1/µm]. */
    double
    meridional_curvature(unsigned int i) const;
    /** Contour points (r, z) of the whole meridian, bottom to top. */
    std::vector<std::array<double, 2>>
    contour() const;
  };

  /** Where the equilibrium family at fixed b, theta loses stability. */
  struct StabilityLimit
  {
    double        volume = 0; ///< V_min [µm^3]
    double        R1     = 0; ///< mid-plane radius at the limit [µm]
    BridgeProfile profile;
    /** "fold" (symmetric mode, minimum of V) or "antisymmetric". */
    std::string mode;
  };

  /**
   * Axisymmetric Young-Laplace bridges at gap b and contact angle theta,
   * by shooting on the arc-length form with fixed-step RK4 (N steps, so
   * that residuals are smooth in the unknowns) and Newton's method, and
   * their stability from the second variation of the surface energy at
   * fixed volume,
   *   Q[f] = int (f'^2 - (k_m^2 + k_phi^2) f^2) r ds
   *          - [k_m cot(theta) r f^2] at both contact lines,
   * with int f r ds = 0. Axisymmetric modes decide stability between
   * parallel plates (Vogel 1987); they are either symmetric about z = 0,
   * lost at a fold of V along the family, or antisymmetric, lost when the
   * Jacobi field with f(0) = 0 meets the natural (Robin) condition
   * f' = k_m cot(theta) f at the plate.
   */
  class YoungLaplaceBridge
  {
  public:
    /**
     * @param plate_gap b [µm]
     * @param contact_angle theta [rad], in (0, pi)
     * @param n_steps RK4 steps per half meridian
     */
    YoungLaplaceBridge(double       plate_gap,
                       double       contact_angle,
                       unsigned int n_steps = 400);

    /** Equilibrium with mid-plane radius R1 (a point of the family). */
    BridgeProfile
    solve_for_midplane_radius(double R1) const;
    /** As above, Newton started from @p guess (continuation). */
    BridgeProfile
    solve_for_midplane_radius(double R1, const BridgeProfile &guess) const;

    /**
     * Equilibrium with volume V on the stable branch. Without a guess it
     * starts from the cylinder of volume V and continues in theta from 90°.
     */
    BridgeProfile
    solve_for_volume(double V) const;
    BridgeProfile
    solve_for_volume(double V, const BridgeProfile &guess) const;

    /**
     * Value of the antisymmetric Jacobi field's boundary residual
     * f'(L) - k_m(L) cot(theta) f(L) for f(0) = 0, f'(0) = 1: it changes
     * sign where the antisymmetric mode becomes neutral.
     */
    double
    antisymmetric_indicator(const BridgeProfile &profile) const;

    /**
     * Smallest eigenvalue of Q[f] = lambda int f^2 r ds restricted to
     * symmetric (with the volume constraint) or antisymmetric f, from a
     * P1 finite-element discretisation with @p n_elements on [0, L]
     * (independent of the shooting criterion). [1/µm^2]
     */
    double
    lowest_eigenvalue(const BridgeProfile &profile,
                      bool                 symmetric,
                      unsigned int         n_elements = 400) const;

    /**
     * Walk the family from @p start (a stable bridge) towards smaller R1
     * and return the first loss of stability, refined to ~1e-10.
     */
    StabilityLimit
    stability_limit(const BridgeProfile &start) const;

    double
    plate_gap() const
    {
      return b;
    }
    double
    contact_angle() const
    {
      return theta;
    }

  private:
    struct Shot;
    Shot
    shoot(double R1, double P, double L, bool keep_nodes) const;
    BridgeProfile
    make_profile(const Shot &shot, double R1, double P, double L) const;
    BridgeProfile
    continue_in_angle(double R1, double P, double L, bool fix_volume, double V)
      const;
    BridgeProfile
    newton(double R1,
           double P,
           double L,
           bool   fix_volume,
           double V,
           double angle) const;

    const double       b;
    const double       theta;
    const unsigned int n_steps;

    /** LU-factorised Jacobians of the last Newton solves (R1 fixed / V fixed).
     */
    struct JacobianCache
    {
      dealii::LAPACKFullMatrix<double> J;
      bool                             valid = false;
    };
    mutable std::array<JacobianCache, 2> jacobian_cache;
  };
} // namespace livebridge
