#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <deal.II/base/parameter_handler.h>

#include <livebridge/biology.h>

#include <vector>

namespace livebridge
{
  /** Numerical parameters of the monolayer films ("Film" section). */
  struct FilmParameters
  {
    /** Regularising diffusivity D_f [µm^2/h]. */
    double diffusivity = 0.0;
    /** Spacing of the radial film mesh and of the plate film grid [µm]. */
    double mesh_spacing = 2.0;
    /** Films on the plates (every level). */
    bool active = true;
    /** "leaves film" | "retracts": plate area a receding foot frees. */
    std::string receding_foot = "leaves film";
    /** 3D scenes: "planar" (PlateFilm) | "radial" (RadialFilm). */
    std::string plate_film = "planar";

    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * The volume books every film keeps (µm^3): what its root fed in, what
   * grew inside it, its volume at the start, and the film steps taken. The
   * balance V_film - V_film(0) - inflow - grown closes to round-off.
   */
  class FilmBooks
  {
  public:
    /** Volume fed in from the root so far [µm^3]. */
    double
    root_inflow() const
    {
      return inflow;
    }
    /** Volume grown inside the film so far [µm^3]. */
    double
    grown() const
    {
      return growth;
    }
    /** Number of film steps taken. */
    unsigned int
    steps() const
    {
      return n_steps;
    }

    /** The books (checkpoints). */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int)
    {
      ar &inflow &growth &initial &n_steps;
    }

  protected:
    /** |V - V(0) - inflow - grown| / max(V, 1) for the film volume V. */
    double
    balance_error_of(const double V) const
    {
      return std::abs(V - initial - inflow - growth) / std::max(V, 1.0);
    }
    double       inflow = 0, growth = 0, initial = 0;
    unsigned int n_steps = 0;
  };

  /**
   * The active spreading film on one plate of an axisymmetric scene: the
   * monolayer density rho(r, t) in [0, 1] obeys (docs/model.md §3.3)
   *   d_t rho + (1/r) d_r (r rho v_s) = D_f (1/r) d_r (r d_r rho)
   *                                     + alpha rho (1 - rho),
   * with rho = 1 under the bridge foot (r <= r_root), i.e. the film is
   * rooted at the contact line and fed by the flux 2 pi r_root h v_s.
   *
   * Scheme: characteristics at Courant number one on a uniform radial mesh
   * (dt = dr / v_s): advection is a shift by one node, exact, so the front
   * moves at exactly v_s and carries no numerical diffusion (which would
   * speed up the logistic front by 2 sqrt(D alpha)). Along a
   * characteristic r rho is conserved without growth (dilution), the
   * logistic growth is integrated exactly, and D_f > 0 adds an implicit,
   * conservative diffusion step. Every transfer of volume is booked, so the
   * film's volume balance closes to round-off. Units: µm, h.
   */
  class RadialFilm : public FilmBooks
  {
  public:
    /**
     * @param r_root initial foot radius [µm]
     * @param r_max extent of the film mesh [µm]
     */
    RadialFilm(const BiologyParameters &biology,
               const FilmParameters    &parameters,
               double                   r_root,
               double                   r_max);

    /**
     * Advance to (at most) time @p t with the foot at @p r_root; the film
     * moves in whole steps of dr / v_s, so its own time lags t by less than
     * one step.
     */
    void
    advance_to(double t, double r_root);

    /**
     * The foot has left the plate (the bridge ruptured there): the film
     * goes on without a root, so nothing feeds it; the plate under the old
     * foot is bare (its tissue left with the bulk). Call advance_to() with
     * r_root = 0 afterwards; a foot that comes back re-roots the film.
     */
    void
    detach();

    /** Film time [h]. */
    double
    time() const
    {
      return t_film;
    }
    /**
     * Leading edge of the film [µm]: the outermost crossing of
     * rho = edge_density. This is R_film. A rho = 1/2 contour is not
     * used: the outward flow dilutes rho like
     * r_root/r, so near the bridge the density at the edge drops below 1/2
     * and that contour lags the cells' edge (docs/model.md, §3).
     */
    double
    front_radius() const;
    /** Outermost rho = 1/2 crossing [µm] (for comparison). */
    double
    half_density_radius() const;
    /** Density that marks the film's leading edge. */
    static constexpr double edge_density = 0.05;
    /** Film volume h int_{r > r_root} rho 2 pi r dr [µm^3]. */
    double
    volume() const;
    /** The radial mesh r_i [µm] (uniform, from the axis). */
    const std::vector<double> &
    nodes() const
    {
      return r;
    }
    /** rho at the nodes (1 under the foot). */
    const std::vector<double> &
    densities() const
    {
      return rho;
    }
    /** |V_film - V_film(0) - inflow - grown| / max(V_film, 1) */
    double
    balance_error() const
    {
      return balance_error_of(volume());
    }

    /** The film's state and books (checkpoints); the grid spacing and
     *  parameters come from the constructor. */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version)
    {
      FilmBooks::serialize(ar, version);
      ar &r &rho &root_node &t_film;
    }

  private:
    void
    step(double dt);
    /** Set rho = 1 under the foot; book the volume that changes hands. */
    void
    set_root(double r_root);

    const BiologyParameters biology;
    const FilmParameters    parameters;
    const double            dr;
    std::vector<double>     r, rho;
    unsigned int            root_node; ///< nodes 0..root_node are the foot
    double                  t_film = 0;
  };
} // namespace livebridge
