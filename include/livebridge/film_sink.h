#pragma once

#include <livebridge/coupling_term.h>
#include <livebridge/film.h>
#include <livebridge/plate_film.h>
#include <livebridge/scene_parameters.h>

#include <array>
#include <optional>

namespace livebridge
{
  /**
   * The active spreading film on each plate as a coupling term
   * (docs/model.md §3.3): before a phase-field step t -> t + dt it advances
   * the film on each plate that carries a foot to t + dt, rooted at that
   * plate's contact radius (RadialFilm) or, in 3D with Film/Plate film =
   * planar, at the foot phi > 1/2 sampled on the plate (PlateFilm), and
   * turns the volume the film took from its root into the sink s_film,
   * spread over a band of thickness h at the plate inside the foot's edge
   * (weight phi). A foot that leaves the plate leaves its radial film
   * spreading on, unrooted. Parameters: the Film section and the film
   * biology (Biology/Film thickness, Spreading velocity, Early phase).
   */
  template <int dim>
  class FilmSink : public CouplingTerm<dim>
  {
  public:
    FilmSink(const SceneParameters          &parameters,
             phase_field::CahnHilliard<dim> &ch);

    std::string
    name() const override
    {
      return "film sink";
    }
    void
    prepare(StepContext<dim> &step) override;
    void
    accept() override;
    void
    reject() override;
    void
    add_books(CouplingBooks &books) const override;
    /** The film sink s_film [1/h] of the step prepared for the output, per
     *  cell (mean over its quadrature points), as `film_sink_per_h`. */
    void
    add_output(dealii::DataOut<dim>   &data_out,
               const StepContext<dim> &step) override;
    /** The film on each plate that has one as its own series,
     *  film_bottom_NNNNN.vtu and film_top_NNNNN.vtu (film_density rho and
     *  film_thickness_um h rho; a line in r at the plate for the radial
     *  film, the plate's grid for the planar one). */
    std::vector<typename CouplingTerm<dim>::SeriesFile>
    write_series(const std::string &directory,
                 unsigned int       counter,
                 double             t) const override;
    void
    save(CheckpointOut &ar) const override;
    void
    load(CheckpointIn &ar) override;

    /** Volume grown in the films so far [µm^3]. */
    double
    grown_volume() const;
    /** h int rho over both plates [µm^3]. */
    double
    film_volume() const;
    /** Leading edge of the film on plate 0 (bottom) or 1 (top) [µm]. */
    std::optional<double>
    film_front(unsigned int plate) const;

  private:
    /** prepare() itself: advance the films and add their sinks. */
    void
    add_film_step(StepContext<dim> &step);
    /**
     * Sink density of one plate's film at the quadrature points: the band
     * inside the foot's edge, given by the contact radius (radial film) or
     * by the plate film's signed distance to the foot (@p plate_film).
     * A negative contact radius: no foot; the band is the layer of
     * thickness h beyond the tissue (phi > 1/2) nearest to the plate, so a
     * bridge that has just left the plate still pays its film's last step.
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
    /** 3D with Film/Plate film = planar: PlateFilm instead of RadialFilm. */
    const bool planar_film;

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
    /** Scene time of the accepted state, and the end of the prepared step. */
    double accepted_time = 0, step_end = 0;
    /** s_film at the quadrature points of the step prepared for an output,
     *  and its cell means. */
    std::vector<double>   output_sink;
    dealii::Vector<float> cell_sink;
  };
} // namespace livebridge
