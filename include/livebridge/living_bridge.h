#pragma once

#include <livebridge/coupling_term.h>
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/scene_parameters.h>

#include <boost/signals2/connection.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace livebridge
{
  template <int dim>
  class PlateMotion;

  /**
   * The living bridge (docs/model.md §3): the coupling terms a scene
   * switches on, composed around the Cahn-Hilliard core by operator
   * splitting, in this order:
   *  - PlateMotion (Geometry/Plate separation speed > 0): ALE stretch of the
   *    mesh between the plates;
   *  - NutrientGrowth (Biology/Growth): quasi-static nutrient c on phi^n and
   *    the growth source Gamma;
   *  - FilmSink (Film/Active): the spreading film on each plate and its sink
   *    s_film at the foot;
   *  - DarcyFlow (Model/Flow = darcy, with growth, films, Korteweg flow or
   *    moving plates): the pressure with div u = Gamma - s_film and u.
   * Each adds its explicit part of the transport of the step t -> t + dt
   * (source Gamma - s_film, velocity u - w, the ALE mass factor), so int phi
   * changes by exactly dt int (Gamma - s_film) and the books V_bulk + V_film
   * - V_0 - (grown in bulk and film) close to the Newton tolerance.
   */
  template <int dim>
  class LivingBridge
  {
  public:
    LivingBridge(const SceneParameters          &parameters,
                 phase_field::CahnHilliard<dim> &ch,
                 double                          initial_gap);
    ~LivingBridge();

    /** Does the scene switch on any coupling term (an open system)? */
    bool
    active() const
    {
      return !terms.empty();
    }

    /** Build the transport of the step t -> t + dt (phi^n is the current
     *  phase-field state) and hand it to the phase-field core. */
    void
    prepare_step(double t, double dt);
    /** The step was accepted. */
    void
    accept_step();
    /** The step was rejected: every term back to time t. */
    void
    reject_step();

    /** Volume grown in the bulk and in the films so far [µm^3]. */
    double
    grown_volume() const
    {
      return books().grown_volume;
    }
    /** h int rho over both plates [µm^3]. */
    double
    film_volume() const
    {
      return books().film_volume;
    }
    /** Leading edge of the film on plate 0 (bottom) or 1 (top) [µm]. */
    std::optional<double>
    film_front(const unsigned int plate) const
    {
      return books().film_front[plate];
    }
    /** Current plate gap [µm]. */
    double
    gap() const;

    /** Every term's fields into the solution files of an output at time
     *  @p t: the terms prepare a step of @p dt from the current state for
     *  the output, add their fields and reject it. */
    void
    add_output(dealii::DataOut<dim> &data_out, double t, double dt);
    /** Every term's own output files of output number @p counter (e.g.
     *  the film on each plate). */
    std::vector<typename CouplingTerm<dim>::SeriesFile>
    write_series(const std::string &directory,
                 unsigned int       counter,
                 double             t) const;

    /** Every term's CouplingTerm::forget_solver_state(). */
    void
    forget_solver_state();
    /** Every term's state, between steps (checkpoints). */
    void
    save(CheckpointOut &ar) const;
    /** Read what save() wrote (the same scene: the same terms). */
    void
    load(CheckpointIn &ar);

  private:
    CouplingBooks
    books() const;

    phase_field::CahnHilliard<dim>                 &ch;
    const double                                    initial_gap;
    std::vector<std::unique_ptr<CouplingTerm<dim>>> terms;
    /** The plate motion among the terms (nullptr: fixed plates). */
    const PlateMotion<dim> *plates = nullptr;
    /** The step prepared for the last output (its fields stay valid until
     *  the next output). */
    StepContext<dim>                   output_step;
    boost::signals2::scoped_connection mesh_connection;
  };
} // namespace livebridge
