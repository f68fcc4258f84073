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

    void
    QuarticDoubleWell::set_wetting(const double sigma, const double cos_theta)
    {
      wetting         = true;
      this->sigma     = sigma;
      this->cos_theta = cos_theta;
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

    double
    QuarticDoubleWell::wall(const double phi) const
    {
      if (!wetting)
        return 0;
      const double s = (phi - ca) / (cb - ca);
      return -sigma * cos_theta * s * s * (3 - 2 * s);
    }

    double
    QuarticDoubleWell::wall_derivative(const double phi) const
    {
      if (!wetting)
        return 0;
      const double s = (phi - m + d) / (2 * d);
      return -(sigma * cos_theta) * 6 * s * (1 - s) / (2 * d);
    }

    double
    QuarticDoubleWell::wall_second(const double phi) const
    {
      if (!wetting)
        return 0;
      const double s = (phi - m + d) / (2 * d);
      return -(sigma * cos_theta) * 6 * (1 - 2 * s) / (4 * d * d);
    }

    double
    QuarticDoubleWell::wall_stabiliser() const
    {
      return wetting ? 3.0 * std::abs(sigma * cos_theta) / (d * d) : 0.0;
    }

    TissueDoubleWell::TissueDoubleWell(const double sigma,
                                       const double epsilon,
                                       const double theta)
        : QuarticDoubleWell(6 * sigma / epsilon, 3 * sigma * epsilon, 0, 1)
    {
      // the profile width of A = 6 sigma/eps, kappa = 3 sigma eps is eps
      this->epsilon = epsilon;
      double c      = std::cos(theta);
      if (std::abs(c) < 1e-14)
        c = 0;
      set_wetting(sigma, c);
    }

    GenericDoubleWell::GenericDoubleWell(const double A,
                                         const double kappa,
                                         const double c_alpha,
                                         const double c_beta)
        : QuarticDoubleWell(A, kappa, c_alpha, c_beta)
    {
    }

    std::vector<std::string>
    free_energy_names()
    {
      return {"tissue", "double well"};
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
      if (!(pf.c_beta > pf.c_alpha))
        throw_input_error(parameters.source(),
                          "Phase field/c_beta",
                          format_number(pf.c_beta),
                          "must exceed Phase field/c_alpha = " +
                            format_number(pf.c_alpha));
      return std::make_shared<GenericDoubleWell>(pf.well_height,
                                                 pf.gradient_coefficient,
                                                 pf.c_alpha,
                                                 pf.c_beta);
    }
  } // namespace phase_field
} // namespace livebridge
