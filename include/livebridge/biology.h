#pragma once

#include <deal.II/base/parameter_handler.h>

namespace livebridge
{
  /**
   * Cell biology shared by all model levels: growth in a proliferating rim
   * of depth lambda at rate alpha = 1/t_d, and loss of cells to monolayer
   * films of thickness h that spread on each plate at speed v_s(t).
   * Units: µm and h. Defaults are the paper's values (docs/model.md §1.1).
   */
  struct BiologyParameters
  {
    /** Cell doubling time t_d [h]. */
    double doubling_time = 18.0;
    /** Proliferation depth lambda [µm]. */
    double proliferation_depth = 42.0;
    /** Monolayer (film) thickness h [µm]. */
    double film_thickness = 14.0;
    /** Spreading velocity v_s after the early phase [µm/h]. */
    double spreading_velocity = 20.0;
    /** Spreading velocity during the early phase [µm/h]. */
    double early_spreading_velocity = 14.0;
    /** Duration of the early spreading phase [h]; 0 switches it off. */
    double early_phase_duration = 0.0;
    /** Growth on/off (every level). */
    bool growth = true;

    void
    declare(dealii::ParameterHandler &prm);

    /** Growth rate alpha = 1/t_d [1/h]. */
    double
    growth_rate() const
    {
      return 1.0 / doubling_time;
    }
    /** Spreading velocity at time t [µm/h]. */
    double
    spreading_velocity_at(const double t) const
    {
      return t < early_phase_duration ? early_spreading_velocity
                                      : spreading_velocity;
    }
    /** Distance a film front has advanced by time t [µm]. */
    double
    spreading_distance(const double t) const;
  };
} // namespace livebridge
