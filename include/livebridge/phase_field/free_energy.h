#pragma once

#include <memory>
#include <string>
#include <vector>

namespace livebridge
{
  class SceneParameters;

  namespace phase_field
  {
    /** A plate energy f_w(phi) with its derivatives and the stabiliser S
     *  that makes f_w + S (phi - m)^2 / 2 convex (convex splitting). */
    struct WallEnergy
    {
      virtual ~WallEnergy() = default;
      virtual double
      value(double phi) const = 0;
      virtual double
      derivative(double phi) const = 0;
      virtual double
      second(double phi) const = 0;
      virtual double
      stabiliser() const = 0;
    };

    /**
     * A free energy of the Cahn-Hilliard core,
     *   F = int f(phi) + kappa/2 |grad phi|^2 dx + int_plates f_w(phi) ds,
     * with its bulk phases (wells) c_alpha (medium) and c_beta (tissue).
     * The assembly, energy() and the block preconditioner all evaluate f, f_w
     * and their derivatives through this one class. For convex splitting,
     * f' = convex_derivative + concave_derivative (the second part has a
     * non-positive derivative), and f_w + S (phi - m)^2 / 2 is convex for
     * the stabiliser S = wall_stabiliser(), m = (c_alpha + c_beta)/2.
     * A new energy (obstacle, logarithmic, ...) is one class derived from
     * this one plus a name in create_free_energy().
     */
    class FreeEnergy
    {
    public:
      virtual ~FreeEnergy() = default;

      /** The name used by Phase field/Free energy. */
      virtual std::string
      name() const = 0;

      /** Bulk phases: the medium c_alpha and the tissue c_beta > c_alpha. */
      virtual double
      c_alpha() const = 0;
      virtual double
      c_beta() const = 0;
      /** Gradient coefficient kappa [energy/length]. */
      virtual double
      gradient_coefficient() const = 0;
      /** Width eps of the 1-D equilibrium profile (c_alpha + c_beta)/2 +
       *  (c_beta - c_alpha)/2 tanh(x/eps) (initial shapes, mesh). */
      virtual double
      interface_width() const = 0;

      /** The tissue fraction s of the 1-D equilibrium profile at the signed
       *  distance d from the surface (d > 0 in the medium): (1 -
       *  tanh(d/eps))/2 unless a free energy has another profile. */
      virtual double
      tissue_profile(double d) const;

      /** The default Mesh/Refinement threshold: cells with max s (1 - s) above
       *  it hold the interface and are refined. */
      virtual double
      band_threshold() const
      {
        return 1e-2;
      }

      /** f, f' and f'' of the bulk density. */
      virtual double
      bulk(double phi) const = 0;
      virtual double
      bulk_derivative(double phi) const = 0;
      virtual double
      bulk_second(double phi) const = 0;
      /** The convex part of f' and its derivative (convex splitting). */
      virtual double
      convex_derivative(double phi) const = 0;
      virtual double
      convex_second(double phi) const = 0;
      /** The concave part of f' (f' = convex + concave). */
      virtual double
      concave_derivative(double phi) const = 0;

      /** The plate (wetting) energy f_w, or nullptr for none. */
      virtual const WallEnergy *
      plate_energy() const
      {
        return nullptr;
      }
      /** Is there a plate (wetting) energy f_w? */
      bool
      has_wall_energy() const
      {
        return plate_energy() != nullptr;
      }
      /** f_w, f_w', f_w'' on the plates (0 without a plate energy). */
      double
      wall(const double phi) const
      {
        return has_wall_energy() ? plate_energy()->value(phi) : 0.0;
      }
      double
      wall_derivative(const double phi) const
      {
        return has_wall_energy() ? plate_energy()->derivative(phi) : 0.0;
      }
      double
      wall_second(const double phi) const
      {
        return has_wall_energy() ? plate_energy()->second(phi) : 0.0;
      }
      /** S that makes f_w + S (phi - m)^2 / 2 convex (convex splitting). */
      double
      wall_stabiliser() const
      {
        return has_wall_energy() ? plate_energy()->stabiliser() : 0.0;
      }

      /** Half the largest |f''| and |f_w''| on [c_alpha, c_beta] (sampled):
       *  the stabilisers of the linearised step. */
      double
      bulk_stabiliser() const;
      double
      linear_wall_stabiliser() const;

      /** c_beta - c_alpha: the scale of phi in tolerances. */
      double
      phase_scale() const
      {
        return c_beta() - c_alpha();
      }
      /** phi scaled to the wells and clamped to [0, 1]. */
      double
      tissue_fraction(double phi) const;
    };

    /**
     * The plate (wetting) energy f_w = -sigma cos(theta) s^2 (3 - 2 s),
     * s = (phi - c_alpha)/(c_beta - c_alpha): the plates' tension difference
     * is -sigma cos(theta) between tissue and medium (Young's law), and
     * f_w' = 0 in both bulk phases, so the wetting acts only at the contact
     * line. stabiliser() = 3 sigma |cos theta| / d^2 (d the half distance of
     * the wells) makes f_w + S (phi - m)^2/2 convex for s in [-1/2, 3/2].
     */
    struct CubicWallEnergy : public WallEnergy
    {
      bool   active    = false;
      double sigma     = 0;
      double cos_theta = 0;
      double ca = 0, cb = 1;

      double
      value(double phi) const override;
      double
      derivative(double phi) const override;
      double
      second(double phi) const override;
      double
      stabiliser() const override;
    };

    /**
     * The plate energy that matches the obstacle profile (1 + sin(x/eps))/2:
     * f_w = -sigma cos(theta) g(phi), g(0) = 0, g(1) = 1, g' = c h(phi (1 -
     * phi)) with h(q) = q / sqrt(q + eta^2) ~ sqrt(q). Along that profile
     * kappa |grad phi| = (8 sigma/pi) sqrt(phi (1 - phi)), so the natural
     * condition kappa d phi/dn = -f_w' sets the angle to theta across the
     * whole interface, not only at phi = 1/2 (the cubic energy does this for
     * the tanh profile of the quartic well and distorts the sine profile
     * near the plate). eta = 0.05 keeps f_w'' bounded (|f_w''| <= sigma
     * |cos theta| c/eta, the stabiliser) and changes g' only where phi (1 -
     * phi) < eta^2; c normalises g(1) = 1.
     */
    struct SineProfileWallEnergy : public WallEnergy
    {
      SineProfileWallEnergy(double sigma, double theta_radians);

      double
      value(double phi) const override;
      double
      derivative(double phi) const override;
      double
      second(double phi) const override;
      double
      stabiliser() const override;

    private:
      double sigma_cos_theta;
      double eta = 0.05;
      double c   = 1;
      /** int_0^x h(t (1 - t)) dt for x in [0, 1]. */
      double
      integral(double x) const;
    };

    /**
     * The quartic double well f = A (phi - c_alpha)^2 (c_beta - phi)^2,
     * gradient coefficient kappa, and optionally the cubic wetting energy.
     * Split: A psi^4 convex, -2 A d^2 psi^2 concave (psi = phi - m). Its
     * wells have the finite curvature f'' = 8 A d^2, so a chemical
     * potential mu shifts the bulk phases by mu / f'' (the trace of tissue
     * that a curved interface leaves in the medium, docs/numerics.md).
     */
    class QuarticDoubleWell : public FreeEnergy
    {
    public:
      double
      c_alpha() const override
      {
        return ca;
      }
      double
      c_beta() const override
      {
        return cb;
      }
      double
      gradient_coefficient() const override
      {
        return kappa;
      }
      double
      interface_width() const override
      {
        return epsilon;
      }
      double
      bulk(double phi) const override;
      double
      bulk_derivative(double phi) const override;
      double
      bulk_second(double phi) const override;
      double
      convex_derivative(double phi) const override;
      double
      convex_second(double phi) const override;
      double
      concave_derivative(double phi) const override;
      const WallEnergy *
      plate_energy() const override
      {
        return wetting.active ? &wetting : nullptr;
      }

    protected:
      /** Well height A, gradient coefficient kappa, wells; no wetting. */
      QuarticDoubleWell(double A, double kappa, double c_alpha, double c_beta);

      double A, kappa, ca, cb;
      /** Midpoint m and half distance d of the wells. */
      double m, d;
      /** Profile width sqrt(kappa / (2 A)) / d. */
      double          epsilon;
      CubicWallEnergy wetting;
    };

    /**
     * The tissue energy: wells 0 (medium) and 1 (tissue), A = 6 sigma/eps,
     * kappa = 3 sigma eps, so that the 1-D profile is (1 + tanh(x/eps))/2
     * with interface tension exactly sigma, and the wetting energy of Young
     * angle theta on both plates (docs/model.md §3).
     */
    class TissueDoubleWell : public QuarticDoubleWell
    {
    public:
      TissueDoubleWell(double sigma, double epsilon, double theta_radians);
      std::string
      name() const override
      {
        return "tissue";
      }
    };

    /**
     * The generic double well of the community benchmarks (PFHub 1):
     * A, kappa, c_alpha, c_beta given, no wetting energy.
     */
    class GenericDoubleWell : public QuarticDoubleWell
    {
    public:
      GenericDoubleWell(double A, double kappa, double c_alpha, double c_beta);
      std::string
      name() const override
      {
        return "double well";
      }
    };

    /**
     * The tissue energy with a double-obstacle potential, regularised in
     * the Moreau-Yosida way: f = W phi (1 - phi) on [delta, 1 - delta]
     * (W = 4 sigma/(pi eps), kappa = 8 sigma eps/pi), continued by stiff
     * wells of curvature P - 2W, P = W/delta, at 0 and 1 (f is C^1 and
     * piecewise quadratic, f' piecewise linear: Newton is semi-smooth).
     * As delta -> 0 this is the double obstacle, whose bulk phases are
     * exactly 0 and 1: a chemical potential mu moves them only by
     * mu/(P - 2W), about delta pi eps kappa_c/4 for a surface of total
     * curvature kappa_c, against eps kappa_c/12 for the quartic well, so the
     * medium keeps (almost) no tissue. The 1-D profile is (1 +
     * sin(x/eps))/2 for |x| < pi eps/2, constant beyond: the same slope at
     * phi = 1/2 as the tanh profile of width eps, tension sigma (to O(delta)).
     * Split: the stiff wells convex, W phi (1 - phi) concave. The wetting
     * energy is SineProfileWallEnergy (the same plate tensions, Young angle
     * theta).
     */
    class ObstacleTissueEnergy : public FreeEnergy
    {
    public:
      /** delta regularises the tissue's well (phi > 1), delta_medium the
       *  medium's (phi < 0); delta_medium <= 0 takes delta for both. */
      ObstacleTissueEnergy(double sigma,
                           double epsilon,
                           double theta_radians,
                           double delta,
                           double delta_medium = 0);
      std::string
      name() const override
      {
        return "tissue obstacle";
      }
      double
      c_alpha() const override
      {
        return 0;
      }
      double
      c_beta() const override
      {
        return 1;
      }
      double
      gradient_coefficient() const override
      {
        return kappa;
      }
      double
      interface_width() const override
      {
        return epsilon;
      }
      double
      bulk(double phi) const override;
      double
      bulk_derivative(double phi) const override;
      double
      bulk_second(double phi) const override;
      double
      convex_derivative(double phi) const override;
      double
      convex_second(double phi) const override;
      double
      concave_derivative(double phi) const override;
      const WallEnergy *
      plate_energy() const override
      {
        return &wetting;
      }
      /** 1e-3: the band reaches the foot of the profile at +-pi eps/2. */
      double
      band_threshold() const override
      {
        return 1e-3;
      }
      /** (1 - sin(d/eps))/2 for |d| < pi eps/2, 0 or 1 beyond. */
      double
      tissue_profile(double d) const override;
      /** The tissue well's regularisation delta (0 < delta < 1/4). */
      double
      regularisation() const
      {
        return delta;
      }
      /** The medium well's regularisation (0 < delta_medium < 1/4). */
      double
      medium_regularisation() const
      {
        return delta_medium;
      }

    private:
      double                epsilon, delta, delta_medium;
      double                W, kappa, P, P_medium;
      SineProfileWallEnergy wetting;
    };

    /**
     * The mobility M(phi^n) = M_0 + K_t s(phi^n)^2 of the Cahn-Hilliard
     * flux, lagged in phi (linear in mu^{n+1}): a constant M_0 plus the
     * tissue's Darcy (Korteweg) flow K_t s^2, s the tissue fraction
     * (K_t = 0: constant mobility).
     */
    struct Mobility
    {
      double constant = 1;
      double tissue   = 0;
      /** M at the tissue fraction s = FreeEnergy::tissue_fraction(phi). */
      double
      at_fraction(const double s) const
      {
        return constant + tissue * s * s;
      }
    };

    /** The names of the free energies, for Phase field/Free energy. */
    std::vector<std::string>
    free_energy_names();

    /** The free energy Phase field/Free energy names, from the scene.
     *  Throws InputError for inconsistent parameters. */
    std::shared_ptr<const FreeEnergy>
    create_free_energy(const SceneParameters &parameters);

    /** The energy of the far medium (CahnHilliardSettings::far_medium_energy)
     *  of 'Phase field/Medium obstacle regularisation'; null when it is 0 or
     *  the free energy is not 'tissue obstacle'. */
    std::shared_ptr<const FreeEnergy>
    create_far_medium_energy(const SceneParameters &parameters);
  } // namespace phase_field
} // namespace livebridge
