#pragma once

#include <livebridge/biology.h>
#include <livebridge/film.h>

#include <array>
#include <functional>
#include <map>
#include <vector>

namespace livebridge
{
  /**
   * The active spreading film on one plate of a 3D scene (docs/model.md §3.3):
   * the monolayer density rho(x, y, t) in [0, 1] on the plate obeys d_t rho +
   * div(rho v) = D_f Lap rho + alpha rho (1 - rho), |v| = v_s pointing away
   * from the bridge foot (the plate area the bridge touches), with rho = 1
   * under the foot: the film is rooted along the whole edge of a foot of any
   * shape and fed by the flux h v_s per unit length of it.
   *
   * Grid: uniform Cartesian cells of side dx = Film/Mesh spacing on the
   * square [-L, L]^2 about the axis (L as RadialFilm's r_max: as far as the
   * film can go by the end time). The foot is a cell indicator (cell
   * centre under the foot), given as a vector over the grid or a callback.
   *
   * Scheme: conservative finite volumes, unsplit, upwind fluxes with a
   * monotonised-central (MC) slope limiter (second order where rho is
   * smooth), dt = dx / (2 sqrt(2) v_s) (the limited outflow through two
   * faces cannot empty a cell); logistic growth integrated exactly per
   * cell; D_f > 0 adds explicit conservative diffusion (sub-stepped).
   * Why not characteristics as in RadialFilm: on a 2-D grid the rays leave
   * the foot in every direction, so a Courant-one shift exists only along
   * the grid axes; interpolation along rays (semi-Lagrangian) is
   * numerically diffusive, and so is any finite-volume scheme at the front.
   * Numerical diffusion D_num turns the logistic front into a pulled
   * Fisher front that runs at v_s + 2 sqrt(D_num alpha) (RadialFilm's
   * header): 6 % for first-order upwinding at dx = 2 µm. We therefore
   * *capture the front kinematically*: a cell may receive film only once
   * the front has reached it, i.e. once its centre is within the distance
   * W(t) - W(s) (W = int_0^t v_s) of the foot at some earlier time s
   * (Huygens' construction from all past feet; for a fixed foot d <= W(t)).
   * Fluxes into cells not yet reached are zero, so the support of rho moves
   * at exactly v_s normal to the foot whatever the diffusion of the scheme
   * inside the film, which only shapes the density behind the front. The
   * reach is kept as m = min over foot states of (d + W when that state
   * appeared), updated only when the foot changes, and a cell is reached
   * when m <= W(t). d is the distance to the foot's edge taken as a smooth
   * curve: each edge cell carries the outward normal of the foot indicator
   * smoothed over 1.5 cells and the point where it is 1/2; the nearest
   * edge cell comes from an exact Euclidean feature transform.
   *
   * Direction of v: the edge's normal at the foot, turning within three
   * cells into the field lines of the edge as a uniform line charge,
   * E(x) = sum ds (x - q) / |x - q|^2: exactly radial outside a round
   * foot, smooth, and filling the whole plate. (v_s grad d / |grad d|
   * would send the film of a polygonal or staircase foot out of its flat
   * sides in parallel strips at density 1 and leave the fans from its
   * corners empty, since a corner emits no flux.)
   *
   * Books (as RadialFilm): the film volume is h dx^2 sum(rho) over the
   * cells outside the foot; the root inflow is the flux out of the foot
   * cells plus the volume that changes hands when the foot moves (cells
   * the foot covers give their film to the bridge; cells a receding foot
   * frees become film of density 1 taken from the bridge, or start bare
   * with Film/Receding foot = retracts); growth is booked per cell. Every
   * flux is between two cells of the grid or between the foot and the film,
   * so balance_error() is at round-off.
   *
   * Limits: the field lines are not normal to the front where the front is
   * not a circle (the straight parts of the offset of a polygon), so there
   * the film behind the front is thinner; the flux out of the foot is
   * h v_s times the edge length on average along the edge, not cell by
   * cell (the staircase). D_f spreads rho only inside the reached region: a
   * film with D_f > 0 does not speed up by 2 sqrt(D_f alpha) as the 1-D
   * film does. A foot change costs a feature transform and the field E
   * (exact within 32 cells of the edge, interpolated from every 4th cell
   * beyond) on the active cells and a margin of 16 (the whole grid only if
   * the foot advanced further than the front travelled since the last
   * change: only then can the reach beyond change). Memory: about 21 bytes per
   * cell (4 million cells for a film 4 mm across at dx = 2 µm). Units: µm, h.
   */
  class PlateFilm : public FilmBooks
  {
  public:
    /** Cell indicator of the foot over the grid, index i + n j. */
    using Foot = std::vector<char>;

    /**
     * @param half_width L of the grid [-L, L]^2 [µm]
     * @param foot initial foot (not film: the initial inflow is zero)
     */
    PlateFilm(const BiologyParameters &biology,
              const FilmParameters    &parameters,
              double                   half_width,
              const Foot              &foot);
    /** The same with the initial foot given as inside(x, y) at the cell
     *  centres. */
    PlateFilm(const BiologyParameters                   &biology,
              const FilmParameters                      &parameters,
              double                                     half_width,
              const std::function<bool(double, double)> &inside);

    /** Cells per side of the grid of half-width @p half_width. */
    static unsigned int
    cells_per_side(double half_width, double dx);

    /** Number of cells along each side. */
    unsigned int
    n_cells_per_side() const
    {
      return n;
    }
    double
    spacing() const
    {
      return dx;
    }
    /** Centre of cell (i, j) [µm]. */
    std::array<double, 2>
    cell_centre(unsigned int i, unsigned int j) const
    {
      return {{(i + 0.5) * dx - L, (j + 0.5) * dx - L}};
    }
    /** Foot sampled at the cell centres: inside(x, y). */
    Foot
    sample_foot(const std::function<bool(double, double)> &inside) const;

    /**
     * Advance to (at most) time @p t with the foot @p foot; the film moves
     * in whole steps of dx / (2 sqrt(2) v_s), so its own time lags t by less
     * than one step.
     */
    void
    advance_to(double t, const Foot &foot);

    /** Length of the next film step [h] (0 when v_s = 0). */
    double
    step_duration() const;

    /** Film time [h]. */
    double
    time() const
    {
      return t_film;
    }
    /** Density that marks the film's leading edge (RadialFilm's). */
    static constexpr double edge_density = RadialFilm::edge_density;
    /**
     * Mean front radius sqrt(A / pi) [µm], A the area of the cells with
     * rho >= edge_density or under the foot: R_film of 3D runs.
     */
    double
    front_radius() const;
    /** Area of the region rho >= edge_density or foot [µm^2]. */
    double
    covered_area() const;
    /**
     * Outermost crossing of rho = edge_density along the ray from
     * (x0, y0) in the direction (ex, ey) (unit), rho bilinear between cell
     * centres; distance from (x0, y0) [µm].
     */
    double
    front_along(double x0, double y0, double ex, double ey) const;
    /** rho bilinear between cell centres at (x, y). */
    double
    density_at(double x, double y) const;
    /** rho of cell (i, j). */
    double
    density(unsigned int i, unsigned int j) const
    {
      return rho[i + std::size_t(n) * j];
    }
    /** Signed distance [µm] (< 0 under the foot) to the foot's edge at
     *  (x, y), nearest cell centre, from the last foot change: known near
     *  the film (the last update's window), stale far beyond it. */
    double
    signed_distance_at(double x, double y) const;
    /** Film volume h dx^2 sum rho outside the foot [µm^3]. */
    double
    volume() const;
    /** |V_film - V_film(0) - inflow - grown| / max(V_film, 1) */
    double
    balance_error() const
    {
      return balance_error_of(volume());
    }
    /**
     * Volume the film took from the bridge at each cell since the last
     * clear_taken() [µm^3], by cell index i + n j: the flux out of each foot
     * cell, the film a foot covered (negative) and the plate it freed. Sums
     * to the change of root_inflow().
     */
    const std::map<std::size_t, double> &
    taken() const
    {
      return taken_volume;
    }
    void
    clear_taken()
    {
      taken_volume.clear();
    }
    /** Cells under the current foot. */
    std::size_t
    foot_cells() const;

    /** The film's state and books (checkpoints). */
    template <class Archive>
    void
    serialize(Archive &ar, const unsigned int version)
    {
      FilmBooks::serialize(ar, version);
      ar &dx &L &n &rho &dist &reach &ex_face &ey_face &foot &taken_volume
        &geometry_window &geometry_travel &travel &t_film &i0 &i1 &j0 &j1;
    }

  private:
    void
    step(double dt);
    /** Set rho = 1 under the foot; book the volume that changes hands;
     *  on a change, recompute distance, ray directions and reach. */
    void
    set_root(const Foot &foot);
    /** Distance, rays and reach on the whole grid or on the active cells
     *  and a margin of window_margin cells. */
    void
    update_geometry(bool whole_grid);
    /** Bounding box [i0, i1) x [j0, j1) of the foot, the reached cells and
     *  the film, widened by @p margin cells. */
    std::array<unsigned int, 4>
                                  active_bounds(unsigned int margin) const;
    static constexpr unsigned int window_margin = 16;
    bool
    reached(std::size_t c) const
    {
      return foot[c] || reach[c] <= travel + 1e-9 * dx;
    }

    BiologyParameters   biology;
    FilmParameters      parameters;
    double              dx, L;
    unsigned int        n;
    std::vector<double> rho;
    /** Signed distance to the foot's edge [µm] (last foot change). */
    std::vector<float> dist;
    /** Reach m: the front reaches a cell when m <= travel [µm]. */
    std::vector<float> reach;
    /** Unit outward ray direction normal to x faces (index i + (n+1) j,
     *  face left of cell i) and y faces (i + n j, below cell j). */
    std::vector<float>            ex_face, ey_face;
    Foot                          foot;
    std::map<std::size_t, double> taken_volume;
    /** Window of the last geometry update and the travel then. */
    std::array<unsigned int, 4> geometry_window{{0, 0, 0, 0}};
    double                      geometry_travel = 0;
    /** travel W(t) = int_0^t v_s [µm]. */
    double travel = 0;
    double t_film = 0;
    /** Cells that may change: [i0, i1) x [j0, j1). */
    unsigned int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  };
} // namespace livebridge
