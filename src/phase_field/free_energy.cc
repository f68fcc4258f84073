/**
 * The free energies of the Cahn-Hilliard core and the choice of one from
 * the scene's parameters.
 */
#include <livebridge/input_error.h>
#include <livebridge/phase_field/free_energy.h>
#include <livebridge/scene_parameters.h>

#include <algorithm>
#include <cmath>

namespace livebridge
{
  namespace phase_field
  {
    double
    FreeEnergy::tissue_fraction(const double phi) const
    {
      return std::clamp((phi - c_alpha()) / (c_beta() - c_alpha()), 0.0, 1.0);
    }

    namespace
    {
      /** Half the largest |g(phi)| over 401 points of [c_alpha, c_beta]. */
      template <typename Curvature>
      double
      half_largest(const FreeEnergy &e, const Curvature &g)
      {
        double largest = 0;
        for (unsigned int k = 0; k <= 400; ++k)
          largest =
            std::max(largest,
                     std::abs(g(e.c_alpha() +
                                (e.c_beta() - e.c_alpha()) * k / 400.0)));
        return 0.5 * largest;
      }
    } // namespace

    double
    FreeEnergy::bulk_stabiliser() const
    {
      return half_largest(*this, [this](const double phi) {
        return bulk_second(phi);
      });
    }

    double
    FreeEnergy::linear_wall_stabiliser() const
    {
      return has_wall_energy() ? half_largest(*this,
                                              [this](const double phi) {
                                                return wall_second(phi);
                                              })
                               : 0.0;
    }

    double
    FreeEnergy::tissue_profile(const double d) const
    {
      return 0.5 * (1 - std::tanh(d / interface_width()));
    }

    QuarticDoubleWell::QuarticDoubleWell(const double A,
                                         const double kappa,
                                         const double c_alpha,
                                         const double c_beta)
        : A(A)
        , kappa(kappa)
        , ca(c_alpha)
        , cb(c_beta)
        , m(0.5 * (c_alpha + c_beta))
        , d(0.5 * (c_beta - c_alpha))
        , epsilon(std::sqrt(kappa / (2 * A)) / d)
    {
    }

    SineProfileWallEnergy::SineProfileWallEnergy(const double sigma,
                                                 const double theta)
        : sigma_cos_theta(sigma * std::cos(theta))
    {
      if (std::abs(std::cos(theta)) < 1e-14)
        sigma_cos_theta = 0;
      c = 1.0 / integral(1.0);
    }

    double
    SineProfileWallEnergy::integral(const double x) const
    {
      // with u = t - 1/2, a^2 = 1/4 + eta^2: h = sqrt(a^2 - u^2) - eta^2 /
      // sqrt(a^2 - u^2), integrated in closed form
      const double a2 = 0.25 + eta * eta, a = std::sqrt(a2);
      const auto   G = [&](const double u) {
        return 0.5 * (u * std::sqrt(a2 - u * u) + a2 * std::asin(u / a)) -
               eta * eta * std::asin(u / a);
      };
      return G(x - 0.5) - G(-0.5);
    }

    double
    SineProfileWallEnergy::value(const double phi) const
    {
      const double x = std::clamp(phi, 0.0, 1.0);
      // g(x) = 1 - g(1 - x): evaluate the shorter integral
      const double g = x <= 0.5 ? c * integral(x) : 1 - c * integral(1 - x);
      return -sigma_cos_theta * g;
    }

    double
    SineProfileWallEnergy::derivative(const double phi) const
    {
      const double q = std::max(phi * (1 - phi), 0.0);
      return -sigma_cos_theta * c * q / std::sqrt(q + eta * eta);
    }

    double
    SineProfileWallEnergy::second(const double phi) const
    {
      const double q = phi * (1 - phi);
      if (q <= 0)
        return 0;
      const double e2 = eta * eta;
      return -sigma_cos_theta * c * (q + 2 * e2) / (2 * std::pow(q + e2, 1.5)) *
             (1 - 2 * phi);
    }

    double
    SineProfileWallEnergy::stabiliser() const
    {
      return std::abs(sigma_cos_theta) * c / eta;
    }

    double
    QuarticDoubleWell::bulk(const double phi) const
    {
      const double a = (phi - ca) * (cb - phi);
      return A * a * a;
    }

    double
    QuarticDoubleWell::bulk_derivative(const double phi) const
    {
      const double psi = phi - m;
      return 4 * A * psi * psi * psi - 4 * A * d * d * psi;
    }

    double
    QuarticDoubleWell::bulk_second(const double phi) const
    {
      const double psi = phi - m;
      return 12 * A * psi * psi - 4 * A * d * d;
    }

    double
    QuarticDoubleWell::convex_derivative(const double phi) const
    {
      const double psi = phi - m;
      return 4 * A * psi * psi * psi;
    }

    double
    QuarticDoubleWell::convex_second(const double phi) const
    {
      const double psi = phi - m;
      return 12 * A * psi * psi;
    }

    double
    QuarticDoubleWell::concave_derivative(const double phi) const
    {
      return -(4 * A * d * d * (phi - m));
    }

    namespace
    {
      /** The cubic wetting energy of tension sigma and Young angle theta
       *  between the wells c_alpha and c_beta. */
      CubicWallEnergy
      cubic_wetting(const double sigma,
                    const double theta,
                    const double c_alpha,
                    const double c_beta)
      {
        CubicWallEnergy w;
        w.active    = true;
        w.sigma     = sigma;
        w.cos_theta = std::cos(theta);
        if (std::abs(w.cos_theta) < 1e-14)
          w.cos_theta = 0;
        w.ca = c_alpha;
        w.cb = c_beta;
        return w;
      }
    } // namespace

    double
    CubicWallEnergy::value(const double phi) const
    {
      if (!active)
        return 0;
      const double s = (phi - ca) / (cb - ca);
      return -sigma * cos_theta * s * s * (3 - 2 * s);
    }

    double
    CubicWallEnergy::derivative(const double phi) const
    {
      if (!active)
        return 0;
      const double s = (phi - ca) / (cb - ca);
      return -(sigma * cos_theta) * 6 * s * (1 - s) / (cb - ca);
    }

    double
    CubicWallEnergy::second(const double phi) const
    {
      if (!active)
        return 0;
      const double s = (phi - ca) / (cb - ca);
      return -(sigma * cos_theta) * 6 * (1 - 2 * s) / ((cb - ca) * (cb - ca));
    }

    double
    CubicWallEnergy::stabiliser() const
    {
      const double d = 0.5 * (cb - ca);
      return active ? 3.0 * std::abs(sigma * cos_theta) / (d * d) : 0.0;
    }

    TissueDoubleWell::TissueDoubleWell(const double sigma,
                                       const double epsilon,
                                       const double theta)
        : QuarticDoubleWell(6 * sigma / epsilon, 3 * sigma * epsilon, 0, 1)
    {
      // the profile width of A = 6 sigma/eps, kappa = 3 sigma eps is eps
      this->epsilon = epsilon;
      wetting       = cubic_wetting(sigma, theta, 0, 1);
    }

    GenericDoubleWell::GenericDoubleWell(const double A,
                                         const double kappa,
                                         const double c_alpha,
                                         const double c_beta)
        : QuarticDoubleWell(A, kappa, c_alpha, c_beta)
    {
    }

    ObstacleTissueEnergy::ObstacleTissueEnergy(const double sigma,
                                               const double epsilon,
                                               const double theta,
                                               const double delta,
                                               const double delta_medium)
        : epsilon(epsilon)
        , delta(delta)
        , delta_medium(delta_medium > 0 ? delta_medium : delta)
        , W(4 * sigma / (M_PI * epsilon))
        , kappa(8 * sigma * epsilon / M_PI)
        , P(W / delta)
        , P_medium(W / this->delta_medium)
        , wetting(sigma, theta)
    {
    }

    double
    ObstacleTissueEnergy::tissue_profile(const double d) const
    {
      const double x = std::clamp(d / epsilon, -0.5 * M_PI, 0.5 * M_PI);
      return 0.5 * (1 - std::sin(x));
    }

    // f' = W (1 - 2 phi) - max(0, W - P_m phi) + max(0, W - P (1 - phi)):
    // the shifted Moreau-Yosida penalty of the constraint 0 <= phi <= 1,
    // P_m = W/delta_medium on the medium's side, P = W/delta on the
    // tissue's. With delta_medium != delta the wells differ in height by
    // W (delta - delta_medium)/2, a linear term c phi that moves mu by a
    // constant and changes neither the flux nor the plate condition.

    double
    ObstacleTissueEnergy::bulk(const double phi) const
    {
      if (phi < delta_medium)
        return 0.5 * (P_medium - 2 * W) * phi * phi;
      const double x = 1 - phi;
      if (x < delta)
        return 0.5 * (P - 2 * W) * x * x + 0.5 * W * (delta - delta_medium);
      return W * phi * (1 - phi) - 0.5 * W * delta_medium;
    }

    double
    ObstacleTissueEnergy::bulk_derivative(const double phi) const
    {
      return convex_derivative(phi) + concave_derivative(phi);
    }

    double
    ObstacleTissueEnergy::bulk_second(const double phi) const
    {
      return convex_second(phi) - 2 * W;
    }

    double
    ObstacleTissueEnergy::convex_derivative(const double phi) const
    {
      return -std::max(0.0, W - P_medium * phi) +
             std::max(0.0, W - P * (1 - phi));
    }

    double
    ObstacleTissueEnergy::convex_second(const double phi) const
    {
      return phi < delta_medium ? P_medium : (phi > 1 - delta ? P : 0.0);
    }

    double
    ObstacleTissueEnergy::concave_derivative(const double phi) const
    {
      return W * (1 - 2 * phi);
    }

    std::vector<std::string>
    free_energy_names()
    {
      return {"tissue", "tissue obstacle", "double well"};
    }

    std::shared_ptr<const FreeEnergy>
    create_free_energy(const SceneParameters &parameters)
    {
      const auto &pf = parameters.phase_field;
      if (pf.free_energy == "tissue")
        return std::make_shared<TissueDoubleWell>(
          parameters.mechanics.surface_tension,
          pf.interface_width,
          parameters.mechanics.contact_angle());
      if (pf.free_energy == "tissue obstacle")
        return std::make_shared<ObstacleTissueEnergy>(
          parameters.mechanics.surface_tension,
          pf.interface_width,
          parameters.mechanics.contact_angle(),
          pf.obstacle_regularisation);
      if (!(pf.c_beta > pf.c_alpha))
        throw_input_error(parameters,
                          "Phase field/c_beta",
                          format_number(pf.c_beta),
                          "must exceed Phase field/c_alpha = " +
                            format_number(pf.c_alpha));
      return std::make_shared<GenericDoubleWell>(pf.well_height,
                                                 pf.gradient_coefficient,
                                                 pf.c_alpha,
                                                 pf.c_beta);
    }

    std::shared_ptr<const FreeEnergy>
    create_far_medium_energy(const SceneParameters &parameters)
    {
      const auto &pf = parameters.phase_field;
      if (pf.free_energy != "tissue obstacle" ||
          pf.medium_obstacle_regularisation == 0)
        return nullptr;
      return std::make_shared<ObstacleTissueEnergy>(
        parameters.mechanics.surface_tension,
        pf.interface_width,
        parameters.mechanics.contact_angle(),
        pf.obstacle_regularisation,
        pf.medium_obstacle_regularisation);
    }
  } // namespace phase_field
} // namespace livebridge
