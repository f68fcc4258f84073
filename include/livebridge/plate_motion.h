#pragma once

#include <livebridge/coupling_term.h>

namespace livebridge
{
  /**
   * Plates pulled apart at Geometry/Plate separation speed v as a coupling
   * term: before a step t -> t + dt the mesh is stretched affinely in z to
   * the gap b(t + dt) = b0 + v (t + dt) (ALE); the step then carries the old
   * mass factor b^n / b^{n+1} and the mesh velocity w = z (db/dt) / b,
   * subtracted from the advecting velocity once the flow has set it.
   */
  template <int dim>
  class PlateMotion : public CouplingTerm<dim>
  {
  public:
    PlateMotion(double                          separation_speed,
                double                          initial_gap,
                phase_field::CahnHilliard<dim> &ch);

    std::string
    name() const override
    {
      return "plate motion";
    }
    void
    prepare(StepContext<dim> &step) override;
    void
    finish(StepContext<dim> &step) override;
    void
    reject() override;
    void
    save(CheckpointOut &ar) const override;
    void
    load(CheckpointIn &ar) override;

    /** The current plate gap [µm]. */
    double
    gap() const
    {
      return current_gap;
    }

  private:
    phase_field::CahnHilliard<dim> &ch;
    const double                    speed, initial_gap;
    double                          current_gap, gap_before_step = 0;
    double                          strain_rate = 0;
  };
} // namespace livebridge
