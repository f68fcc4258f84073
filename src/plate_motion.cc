/**
 * Moving plates: the ALE stretch of the phase-field mesh.
 */
#include <deal.II/fe/fe_values.h>

#include <livebridge/plate_motion.h>
#include <livebridge/serialization.h>

namespace livebridge
{
  using namespace dealii;

  template <int dim>
  PlateMotion<dim>::PlateMotion(const double                    speed,
                                const double                    initial_gap,
                                phase_field::CahnHilliard<dim> &ch)
      : ch(ch)
      , speed(speed)
      , initial_gap(initial_gap)
      , current_gap(initial_gap)
  {
  }

  template <int dim>
  void
  PlateMotion<dim>::prepare(StepContext<dim> &step)
  {
    gap_before_step = current_gap;
    if (step.for_output)
      {
        // the velocity of the plates now; the mesh stays where it is
        strain_rate = speed / current_gap;
        return;
      }
    const double new_gap          = initial_gap + speed * (step.t + step.dt);
    step.transport.old_mass_scale = current_gap / new_gap;
    strain_rate                   = speed / new_gap;
    ch.stretch_gap(new_gap);
    current_gap = new_gap;
  }

  template <int dim>
  void
  PlateMotion<dim>::finish(StepContext<dim> &step)
  {
    if (strain_rate == 0)
      return;
    // the advecting velocity is u - w, w = z (db/dt) / b
    auto              &velocity = step.velocity();
    const auto        &dofs     = ch.get_dof_handler();
    const auto        &quad     = ch.cell_quadrature();
    const unsigned int nq       = quad.size();
    FEValues<dim>      fv(dofs.get_fe(), quad, update_quadrature_points);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          const std::size_t first = cell->active_cell_index() * nq;
          for (unsigned int k = 0; k < nq; ++k)
            velocity[first + k][dim - 1] -=
              strain_rate * fv.quadrature_point(k)[dim - 1];
        }
  }

  template <int dim>
  void
  PlateMotion<dim>::reject()
  {
    if (current_gap != gap_before_step)
      {
        ch.stretch_gap(gap_before_step);
        current_gap = gap_before_step;
      }
  }

  template <int dim>
  void
  PlateMotion<dim>::save(CheckpointOut &ar) const
  {
    ar << current_gap << gap_before_step << strain_rate;
  }

  template <int dim>
  void
  PlateMotion<dim>::load(CheckpointIn &ar)
  {
    ar >> current_gap >> gap_before_step >> strain_rate;
  }

  template class PlateMotion<2>;
  template class PlateMotion<3>;
} // namespace livebridge
