#pragma once

#include <deal.II/base/tensor.h>

#include <livebridge/darcy.h>
#include <livebridge/film.h>
#include <livebridge/nutrient.h>
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/plate_film.h>
#include <livebridge/scene_parameters.h>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace livebridge
{
  /**
   * The living bridge (DESIGN.md §3): couples the Cahn-Hilliard core to the
   * biology a scene switches on, one explicit (operator-split) step at a
   * time. Before a phase-field step t -> t + dt it
   *  - moves the plates (Geometry/Plate separation speed) by stretching the
   *    mesh in z, with the ALE mesh velocity and old-mass factor,
   *  - solves the quasi-static nutrient c on phi^n and sets the growth
   *    Gamma = alpha phi c (Biology/Growth),
   *  - advances the film on each plate that carries a foot to t + dt with
   *    its root at that plate's contact radius (RadialFilm) or, in 3D, at
   *    the foot phi > 1/2 sampled on the plate (PlateFilm), and turns the
   *    volume the film took from its root into the sink s_film, spread over
   *    a band of thickness h at the plate inside the foot's edge (weight
   *    phi),
   *  - solves the Darcy pressure with div u = Gamma - s_film (Model/Flow),
   * and hands source Gamma - s_film and velocity u - w to the phase-field
   * step. int phi then changes by exactly dt int (Gamma - s_film), so the
   * books V_bulk + V_film - V_0 - (grown in bulk and film) close to the
   * Newton tolerance.
   */
  template <int dim>
  class LivingBridge
  {
  public:
    LivingBridge(const SceneParameters          &parameters,
                 phase_field::CahnHilliard<dim> &ch,
                 double                          initial_gap);

    /** Does the scene have any growth, film, flow or moving plate? */
    bool
    active() const
    {
      return growth_on || film_on || flow_on || separation_speed > 0;
    }

    /** Set up fields, films and the transport of the step t -> t + dt
     *  (phi^n is the current phase-field state). */
    void
    prepare_step(double t, double dt);
    /** The step was accepted: book growth, keep the films. */
    void
    accept_step();
    /** The step was rejected: films and plates back to time t. */
    void
    reject_step();

    /** Volume grown in the bulk and in the films so far [µm^3]. */
    double
    grown_volume() const;
    /** h int rho over both plates [µm^3]. */
    double
    film_volume() const;
    /** Leading edge of the film on plate 0 (bottom) or 1 (top) [µm]. */
    std::optional<double>
    film_front(unsigned int plate) const;
    /** Current plate gap [µm]. */
    double
    gap() const
    {
      return current_gap;
    }
    /** int Gamma of the last prepared step [µm^3/h]. */
    double
    growth_rate() const
    {
      return last_growth_rate;
    }

  private:
    double
    gap_at(double t) const
    {
      return initial_gap + separation_speed * t;
    }
    /**
     * Sink density of one plate's film at the quadrature points: the band
     * inside the foot's edge, given by the contact radius (radial film) or
     * by the plate film's signed distance to the foot (@p plate_film).
     */
    void
    add_film_sink(unsigned int         plate,
                  double               contact_radius,
                  double               rate,
                  std::vector<double> &source,
                  const PlateFilm     *plate_film = nullptr) const;
    /**
     * 3D: the foot on @p plate as the indicator phi > 1/2 at the centres of
     * the cells of a plate film grid of @p n x @p n cells of side @p dx
     * about the axis. Every rank samples the plate faces it owns; the
     * result is the same on all ranks.
     */
    PlateFilm::Foot
    sample_foot(unsigned int plate, unsigned int n, double dx) const;
    /** Largest |(x, y)| of the plate vertices (all ranks). */
    double
    plate_extent() const;

    const SceneParameters          &parameters;
    phase_field::CahnHilliard<dim> &ch;
    const bool                      growth_on, film_on, flow_on;
    /** 3D with Film/Plate film = planar: PlateFilm instead of RadialFilm. */
    const bool   planar_film;
    const double separation_speed, initial_gap;
    double       current_gap;

    std::unique_ptr<NutrientSolver<dim>> nutrient;
    std::unique_ptr<DarcySolver<dim>>    darcy;
    /** Cells of the mesh the fields were set up on (-1: never). */
    long long                          fields_mesh_cells = -1;
    bool                               fields_need_setup = true;
    boost::signals2::scoped_connection mesh_connection;

    /**
     * A plate's film and the film quantities at its previous step. The film
     * moves in whole steps of dr/v_s; the bulk sees its root inflow, and
     * the books its volume and growth, interpolated linearly in time between
     * film steps, so the sink is smooth in time and the balance (which
     * holds at every film step) holds at every bulk step.
     */
    struct FilmTrack
    {
      /** One of the two: the radial film (axisymmetric, 2-D, or 3D with
       *  Film/Plate film = radial) or the plate film (3D). */
      std::optional<RadialFilm> radial;
      std::optional<PlateFilm>  planar;
      /** Plate film: the foot sampled for the current step. */
      PlateFilm::Foot foot;
      /** Scene time at which this film's clock started [h]. */
      double t_start = 0;
      /** The foot left the plate and the radial film goes on unrooted. */
      bool detached = false;
      /** Scene time, inflow, volume, growth, front of the previous step. */
      double t0 = 0, inflow0 = 0, volume0 = 0, grown0 = 0, front0 = 0;
      /** Step the film until its time reaches scene time @p t. */
      void
      advance_past(double                   t,
                   double                   r_root,
                   const BiologyParameters &bio,
                   double                   dr);
      /** Linear interpolation of (at previous step, now) at scene time t. */
      double
      at(double t, double previous, double now) const;
      double
      t1() const
      {
        return t_start + time();
      }
      double
      time() const
      {
        return radial ? radial->time() : planar->time();
      }
      double
      root_inflow() const
      {
        return radial ? radial->root_inflow() : planar->root_inflow();
      }
      double
      volume() const
      {
        return radial ? radial->volume() : planar->volume();
      }
      double
      grown() const
      {
        return radial ? radial->grown() : planar->grown();
      }
      /** R_film: leading edge (radial), mean front radius (planar). */
      double
      front_radius() const
      {
        return radial ? radial->front_radius() : planar->front_radius();
      }
    };
    std::array<std::optional<FilmTrack>, 2> films, saved_films;
    double grown_bulk = 0, pending_growth = 0, last_growth_rate = 0;
    double gap_before_step = 0;
    /** Scene time of the accepted state, and the end of the prepared step. */
    double accepted_time = 0, step_end = 0;
  };
} // namespace livebridge
