#pragma once

#include <deal.II/base/function.h>

#include <livebridge/phase_field/free_energy.h>

#include <memory>
#include <string>
#include <vector>

namespace livebridge
{
  class SceneParameters;

  namespace phase_field
  {
    /**
     * Where an initial shape lives: the plate gap b (plates at z = -b/2,
     * +b/2), the truncation radius and whether dim = 2 means (r, z).
     */
    struct ShapeFrame
    {
      double plate_gap     = 1;
      double domain_radius = 1;
      bool   axisymmetric  = true;
    };

    /**
     * An initial phase field. Shapes given by a signed distance d (> 0
     * outside the tissue) take the equilibrium profile of the free energy
     * across it, c_alpha + (c_beta - c_alpha) s(d), s =
     * FreeEnergy::tissue_profile.
     * A new shape is one class derived from this one plus a line in
     * initial_shape.cc's registry (its name then becomes a value of
     * Initial condition/Shape).
     */
    template <int dim>
    class InitialShape : public dealii::Function<dim>
    {
    public:
      InitialShape(const FreeEnergy &energy, const ShapeFrame &frame);

    protected:
      /** phi at signed distance @p d from the tissue surface. */
      double
      profile(double d) const;
      /** Distance from the axis: r in (r,z), |x| in a slab, the 3D radius. */
      static double
      radial(const dealii::Point<dim> &x);

      const FreeEnergy &energy;
      ShapeFrame        frame;
    };

    /** The names of the initial shapes, for Initial condition/Shape. */
    std::vector<std::string>
    initial_shape_names();

    /** The initial shape the scene names, on @p frame. */
    template <int dim>
    std::unique_ptr<InitialShape<dim>>
    create_initial_shape(const SceneParameters &parameters,
                         const FreeEnergy      &energy,
                         const ShapeFrame      &frame);
  } // namespace phase_field
} // namespace livebridge
