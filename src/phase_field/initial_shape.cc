/**
 * The initial shapes of the phase-field level.
 */
#include <deal.II/base/numbers.h>

#include <livebridge/phase_field/initial_shape.h>
#include <livebridge/scene_parameters.h>

#include <cmath>
#include <functional>
#include <map>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    template <int dim>
    InitialShape<dim>::InitialShape(const FreeEnergy &energy,
                                    const ShapeFrame &frame)
        : energy(energy)
        , frame(frame)
    {
    }

    template <int dim>
    double
    InitialShape<dim>::profile(const double d) const
    {
      return energy.c_alpha() + energy.phase_scale() * energy.tissue_profile(d);
    }

    template <int dim>
    double
    InitialShape<dim>::radial(const Point<dim> &x)
    {
      return dim == 3 ? std::hypot(x[0], x[1]) : std::abs(x[0]);
    }

    namespace
    {
      constexpr double pi = numbers::PI;

      /** The aggregate: a sphere cut by the plates, of volume V0, its
       *  radius optionally perturbed as Rs (1 + a sin(pi z / b)) (the
       *  antisymmetric mode, which seeds the pinch-off; Rs corrected so
       *  that the volume stays V0). */
      template <int dim>
      class CompressedSphere : public InitialShape<dim>
      {
      public:
        CompressedSphere(const SceneParameters &p,
                         const FreeEnergy      &e,
                         const ShapeFrame      &f)
            : InitialShape<dim>(e, f)
            , a(p.phase_field.perturbation)
        {
          const double b  = f.plate_gap;
          const double V0 = p.geometry.initial_volume();
          // pi int (Rs^2 (1 + a s)^2 - z^2) dz = pi (Rs^2 b (1 + a^2/2) -
          // b^3/12): the odd term integrates to zero
          radius =
            std::sqrt((V0 / pi + b * b * b / 12) / (b * (1 + a * a / 2)));
        }
        double
        value(const Point<dim> &x, const unsigned int = 0) const override
        {
          const double z = x[dim - 1];
          return this->profile(
            std::hypot(this->radial(x), z) -
            radius * (1 + a * std::sin(pi * z / this->frame.plate_gap)));
        }

      private:
        double a, radius;
      };

      /** A cylinder r = Rm (1 + a sin(pi z / b)) between the plates, Rm
       *  given or from the volume V0. */
      template <int dim>
      class Cylinder : public InitialShape<dim>
      {
      public:
        Cylinder(const SceneParameters &p,
                 const FreeEnergy      &e,
                 const ShapeFrame      &f)
            : InitialShape<dim>(e, f)
            , a(p.phase_field.perturbation)
        {
          const double b  = f.plate_gap;
          const double V0 = p.geometry.initial_volume();
          radius          = p.phase_field.cylinder_radius > 0
                              ? p.phase_field.cylinder_radius
                              : std::sqrt(V0 / (pi * b * (1 + a * a / 2)));
        }
        double
        value(const Point<dim> &x, const unsigned int = 0) const override
        {
          const double b = this->frame.plate_gap;
          return this->profile(
            this->radial(x) - radius * (1 + a * std::sin(pi * x[dim - 1] / b)));
        }

      private:
        double a, radius;
      };

      /** A spherical cap on the bottom plate at angle Cap angle, of the
       *  volume of a sphere of radius Cap radius (0: R0). */
      template <int dim>
      class SessileCap : public InitialShape<dim>
      {
      public:
        SessileCap(const SceneParameters &p,
                   const FreeEnergy      &e,
                   const ShapeFrame      &f)
            : InitialShape<dim>(e, f)
        {
          const auto  &ic = p.phase_field;
          const double al = ic.cap_angle * pi / 180;
          const double c  = std::cos(al);
          const double Rv =
            ic.cap_radius > 0 ? ic.cap_radius : p.geometry.aggregate_radius;
          const double Vc = 4.0 / 3.0 * pi * Rv * Rv * Rv;
          radius          = std::cbrt(3 * Vc / (pi * (2 - 3 * c + c * c * c)));
          centre          = -f.plate_gap / 2 - radius * c;
        }
        double
        value(const Point<dim> &x, const unsigned int = 0) const override
        {
          return this->profile(
            std::hypot(this->radial(x), x[dim - 1] - centre) - radius);
        }

      private:
        double radius, centre;
      };

      /** The cosine field of PFHub benchmark 1, in coordinates from the
       *  lower left corner of the domain. */
      template <int dim>
      class Cosine : public InitialShape<dim>
      {
      public:
        Cosine(const SceneParameters &p,
               const FreeEnergy      &e,
               const ShapeFrame      &f)
            : InitialShape<dim>(e, f)
            , mean(p.phase_field.cosine_mean)
            , amplitude(p.phase_field.cosine_amplitude)
        {
        }
        double
        value(const Point<dim> &x, const unsigned int = 0) const override
        {
          const auto  &f = this->frame;
          const double X = x[0] + (f.axisymmetric ? 0.0 : f.domain_radius);
          const double Y =
            (dim == 3 ? x[1] + f.domain_radius : x[dim - 1] + f.plate_gap / 2);
          const double c1 = std::cos(0.13 * X) * std::cos(0.087 * Y);
          return mean + amplitude *
                          (std::cos(0.105 * X) * std::cos(0.11 * Y) + c1 * c1 +
                           std::cos(0.025 * X - 0.15 * Y) *
                             std::cos(0.07 * X - 0.02 * Y));
        }

      private:
        double mean, amplitude;
      };

      template <int dim>
      using Factory = std::function<std::unique_ptr<InitialShape<
        dim>>(const SceneParameters &, const FreeEnergy &, const ShapeFrame &)>;

      template <int dim, template <int> class Shape>
      Factory<dim>
      factory()
      {
        return [](const SceneParameters &p,
                  const FreeEnergy      &e,
                  const ShapeFrame      &f) {
          return std::make_unique<Shape<dim>>(p, e, f);
        };
      }

      /** The registry: name -> shape. */
      template <int dim>
      const std::map<std::string, Factory<dim>> &
      registry()
      {
        static const std::map<std::string, Factory<dim>> shapes = {
          {"compressed sphere", factory<dim, CompressedSphere>()},
          {"cylinder", factory<dim, Cylinder>()},
          {"sessile cap", factory<dim, SessileCap>()},
          {"cosine", factory<dim, Cosine>()}};
        return shapes;
      }
    } // namespace

    std::vector<std::string>
    initial_shape_names()
    {
      std::vector<std::string> names;
      for (const auto &[name, make] : registry<2>())
        names.push_back(name);
      return names;
    }

    template <int dim>
    std::unique_ptr<InitialShape<dim>>
    create_initial_shape(const SceneParameters &p,
                         const FreeEnergy      &e,
                         const ShapeFrame      &f)
    {
      const auto &shapes = registry<dim>();
      const auto  it     = shapes.find(p.phase_field.shape);
      if (it == shapes.end())
        throw std::invalid_argument("unknown initial shape '" +
                                    p.phase_field.shape + "'");
      return it->second(p, e, f);
    }

    template class InitialShape<2>;
    template class InitialShape<3>;
    template std::unique_ptr<InitialShape<2>>
    create_initial_shape<2>(const SceneParameters &,
                            const FreeEnergy &,
                            const ShapeFrame &);
    template std::unique_ptr<InitialShape<3>>
    create_initial_shape<3>(const SceneParameters &,
                            const FreeEnergy &,
                            const ShapeFrame &);
  } // namespace phase_field
} // namespace livebridge
