/**
 * PlateFilm, part 1: the film on the grid (transport, growth, root
 * inflow) and what it reports.
 */
#include <deal.II/base/numbers.h>

#include <livebridge/plate_film.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace livebridge
{
  namespace
  {
    constexpr double far_away = 1e20;

    /** Monotonised-central limited slope. */
    double
    mc_slope(const double minus, const double plus)
    {
      if (minus * plus <= 0)
        return 0.0;
      const double s = minus > 0 ? 1.0 : -1.0;
      return s * std::min({0.5 * std::abs(minus + plus),
                           2 * std::abs(minus),
                           2 * std::abs(plus)});
    }
  } // namespace

  PlateFilm::PlateFilm(const BiologyParameters &biology,
                       const FilmParameters    &parameters,
                       const double             half_width,
                       const Foot              &initial_foot)
      : biology(biology)
      , parameters(parameters)
      , dx(parameters.mesh_spacing)
  {
    n                   = cells_per_side(half_width, dx);
    L                   = 0.5 * n * dx;
    const std::size_t N = std::size_t(n) * n;
    if (initial_foot.size() != N)
      throw std::invalid_argument("PlateFilm: foot of the wrong size");
    rho.assign(N, 0.0);
    dist.assign(N, float(far_away));
    reach.assign(N, std::numeric_limits<float>::max());
    ex_face.assign(std::size_t(n + 1) * n, 0.0f);
    ey_face.assign(std::size_t(n + 1) * n, 0.0f);
    foot.assign(N, 0);
    for (std::size_t c = 0; c < N; ++c)
      if (initial_foot[c])
        {
          foot[c] = 1;
          rho[c]  = 1.0;
        }
    update_geometry(true); // even if the foot is empty
    initial = volume();
  }

  unsigned int
  PlateFilm::cells_per_side(const double half_width, const double dx)
  {
    if (!(half_width > 4 * dx))
      throw std::invalid_argument("PlateFilm: the grid must be wider than "
                                  "8 cells");
    return 2 * static_cast<unsigned int>(std::ceil(half_width / dx - 1e-9));
  }

  namespace
  {
    PlateFilm::Foot
    sample(const unsigned int                         n,
           const double                               dx,
           const std::function<bool(double, double)> &inside)
    {
      const double    L = 0.5 * n * dx;
      PlateFilm::Foot f(std::size_t(n) * n, 0);
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int i = 0; i < n; ++i)
          f[i + std::size_t(n) * j] =
            inside((i + 0.5) * dx - L, (j + 0.5) * dx - L) ? 1 : 0;
      return f;
    }
  } // namespace

  PlateFilm::PlateFilm(const BiologyParameters                   &biology,
                       const FilmParameters                      &parameters,
                       const double                               half_width,
                       const std::function<bool(double, double)> &inside)
      : PlateFilm(biology,
                  parameters,
                  half_width,
                  sample(cells_per_side(half_width, parameters.mesh_spacing),
                         parameters.mesh_spacing,
                         inside))
  {
  }

  PlateFilm::Foot
  PlateFilm::sample_foot(
    const std::function<bool(double, double)> &inside) const
  {
    return sample(n, dx, inside);
  }

  std::size_t
  PlateFilm::foot_cells() const
  {
    return std::count(foot.begin(), foot.end(), char(1));
  }

  double
  PlateFilm::volume() const
  {
    double v = 0;
    for (unsigned int j = j0; j < j1; ++j)
      for (unsigned int i = i0; i < i1; ++i)
        {
          const std::size_t c = i + std::size_t(n) * j;
          if (!foot[c])
            v += rho[c];
        }
    return biology.film_thickness * dx * dx * v;
  }

  std::array<unsigned int, 4>
  PlateFilm::active_bounds(const unsigned int margin) const
  {
    unsigned int a0 = n, a1 = 0, b0 = n, b1 = 0;
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
        if (reached(i + std::size_t(n) * j) || rho[i + std::size_t(n) * j] != 0)
          {
            a0 = std::min(a0, i);
            a1 = std::max(a1, i + 1);
            b0 = std::min(b0, j);
            b1 = std::max(b1, j + 1);
          }
    if (a1 == 0)
      a0 = b0 = a1 = b1 = n / 2;
    return {{a0 >= margin ? a0 - margin : 0,
             std::min(n, a1 + margin),
             b0 >= margin ? b0 - margin : 0,
             std::min(n, b1 + margin)}};
  }

  void
  PlateFilm::set_root(const Foot &new_foot)
  {
    if (new_foot.size() != foot.size())
      throw std::invalid_argument("PlateFilm: foot of the wrong size");
    const double w       = biology.film_thickness * dx * dx;
    const bool   retract = parameters.receding_foot == "retracts";
    bool         changed = false, whole_grid = false;
    const auto  &g = geometry_window;
    for (std::size_t c = 0; c < foot.size(); ++c)
      {
        const bool now = new_foot[c] != 0;
        if (bool(foot[c]) == now)
          continue;
        changed = true;
        if (now)
          {
            const unsigned int i = c % n, j = c / n;
            if (i < g[0] || i >= g[1] || j < g[2] || j >= g[3] ||
                dist[c] > travel - geometry_travel)
              whole_grid = true;
            // the foot covers film: its volume goes to the bridge
            inflow -= w * rho[c];
            taken_volume[c] -= w * rho[c];
            rho[c] = 1.0;
          }
        else
          {
            // freed plate: film of density 1 from the bridge, or bare
            inflow += retract ? 0.0 : w;
            if (!retract)
              taken_volume[c] += w;
            rho[c] = retract ? 0.0 : 1.0;
          }
        foot[c] = now ? 1 : 0;
      }
    if (!changed)
      return;
    // The reach beyond the active window can only change if the foot
    // advanced by more than the front travelled since the last update
    // (d_new >= d_old - delta, delta the largest distance of a newly
    // covered cell from the old foot): then the whole grid is updated.
    update_geometry(whole_grid);
  }

  double
  PlateFilm::step_duration() const
  {
    const double v = biology.spreading_velocity_at(t_film);
    // Courant numbers C_x + C_y <= 1/2: the MC-limited outflow through two
    // faces, at most 2 C rho each, cannot empty a cell
    return v > 0 ? dx / (2 * std::sqrt(2.0) * v) : 0.0;
  }

  void
  PlateFilm::step(const double dt)
  {
    const double v     = biology.spreading_velocity_at(t_film);
    const double w     = biology.film_thickness * dx * dx;
    const double alpha = biology.growth_rate();
    travel += v * dt;
    // the front may cross the outermost margin cells: widen the active box
    i0 = i0 > 0 ? i0 - 1 : 0;
    j0 = j0 > 0 ? j0 - 1 : 0;
    i1 = std::min(n, i1 + 1);
    j1 = std::min(n, j1 + 1);
    // the rays and distances are known in the window of the last update:
    // renew it before the active cells reach its edge
    {
      const auto &g = geometry_window;
      if ((i0 < g[0] + 2 && g[0] > 0) || (j0 < g[2] + 2 && g[2] > 0) ||
          (i1 + 2 > g[1] && g[1] < n) || (j1 + 2 > g[3] && g[3] < n))
        update_geometry(false);
    }
    if (i0 < 2 || j0 < 2 || i1 + 2 > n || j1 + 2 > n)
      for (unsigned int j = j0; j < j1; ++j)
        for (unsigned int i = i0; i < i1; ++i)
          if ((i < 3 || j < 3 || i + 3 >= n || j + 3 >= n) &&
              !foot[i + std::size_t(n) * j] && reached(i + std::size_t(n) * j))
            throw std::runtime_error("PlateFilm: the film reached the end of "
                                     "its grid");
    const unsigned int  bw = i1 - i0, bh = j1 - j0;
    std::vector<double> change(std::size_t(bw) * bh, 0.0);
    auto local = [&](unsigned int i, unsigned int j) -> double & {
      return change[(i - i0) + std::size_t(bw) * (j - j0)];
    };
    auto value = [&](int i, int j) {
      if (i < 0 || j < 0 || i >= int(n) || j >= int(n))
        return 0.0;
      return rho[i + std::size_t(n) * j];
    };
    double root_flux = 0; // volume out of the foot / (h dx dt)
    // One face between cells a = (ia, ja) and b = a + (di, dj) with unit
    // normal component e (> 0: from a to b): upwind, MC-limited, and zero
    // unless both cells have been reached.
    auto face = [&](const unsigned int ia,
                    const unsigned int ja,
                    const int          di,
                    const int          dj,
                    const double       e) {
      const std::size_t a = ia + std::size_t(n) * ja;
      const std::size_t b = (ia + di) + std::size_t(n) * (ja + dj);
      if ((foot[a] && foot[b]) || e == 0 || !reached(a) || !reached(b))
        return;
      const double u  = v * e;
      const double C  = std::abs(u) * dt / dx;
      const int    ib = ia + di, jb = ja + dj;
      double       q;
      if (u > 0)
        q = rho[a] + 0.5 * (1 - C) *
                       mc_slope(rho[a] - value(int(ia) - di, int(ja) - dj),
                                rho[b] - rho[a]);
      else
        q = rho[b] +
            0.5 * (1 - C) *
              mc_slope(rho[b] - value(ib + di, jb + dj), rho[a] - rho[b]);
      const double F = u * q * dt / dx; // density moved from a to b
      if (foot[a])
        {
          root_flux += F;
          taken_volume[a] += w * F;
        }
      else
        local(ia, ja) -= F;
      if (foot[b])
        {
          root_flux -= F;
          taken_volume[b] -= w * F;
        }
      else
        local(ia + di, ja + dj) += F;
    };
    for (unsigned int j = j0; j < j1; ++j)
      for (unsigned int i = i0; i + 1 < i1; ++i)
        face(i, j, 1, 0, ex_face[(i + 1) + std::size_t(n + 1) * j]);
    for (unsigned int j = j0; j + 1 < j1; ++j)
      for (unsigned int i = i0; i < i1; ++i)
        face(i, j, 0, 1, ey_face[i + std::size_t(n) * (j + 1)]);
    // advection and exact logistic growth
    const double e = std::exp(alpha * dt);
    for (unsigned int j = j0; j < j1; ++j)
      for (unsigned int i = i0; i < i1; ++i)
        {
          const std::size_t c = i + std::size_t(n) * j;
          if (foot[c])
            continue;
          rho[c] += local(i, j);
          const double old = rho[c];
          if (old != 0)
            {
              rho[c] = old * e / (1.0 - old + old * e);
              growth += w * (rho[c] - old);
            }
        }
    inflow += w * root_flux;
    // explicit conservative diffusion inside the reached region
    if (parameters.diffusivity > 0)
      {
        const double       D = parameters.diffusivity;
        const unsigned int m =
          std::max(1u, unsigned(std::ceil(dt * D / (0.2 * dx * dx))));
        const double c = dt / m * D / (dx * dx);
        for (unsigned int s = 0; s < m; ++s)
          {
            std::fill(change.begin(), change.end(), 0.0);
            double root  = 0;
            auto   dface = [&](const std::size_t  a,
                             const std::size_t  b,
                             const unsigned int ia,
                             const unsigned int ja,
                             const unsigned int ib,
                             const unsigned int jb) {
              if ((foot[a] && foot[b]) || !reached(a) || !reached(b))
                return;
              const double F = c * (rho[a] - rho[b]);
              if (foot[a])
                {
                  root += F;
                  taken_volume[a] += w * F;
                }
              else
                local(ia, ja) -= F;
              if (foot[b])
                {
                  root -= F;
                  taken_volume[b] -= w * F;
                }
              else
                local(ib, jb) += F;
            };
            for (unsigned int j = j0; j < j1; ++j)
              for (unsigned int i = i0; i < i1; ++i)
                {
                  const std::size_t a = i + std::size_t(n) * j;
                  if (i + 1 < i1)
                    dface(a, a + 1, i, j, i + 1, j);
                  if (j + 1 < j1)
                    dface(a, a + n, i, j, i, j + 1);
                }
            for (unsigned int j = j0; j < j1; ++j)
              for (unsigned int i = i0; i < i1; ++i)
                if (!foot[i + std::size_t(n) * j])
                  rho[i + std::size_t(n) * j] += local(i, j);
            inflow += w * root;
          }
      }
    t_film += dt;
    ++n_steps;
  }

  void
  PlateFilm::advance_to(const double t, const Foot &new_foot)
  {
    set_root(new_foot);
    for (;;)
      {
        const double dt = step_duration();
        if (!(dt > 0))
          {
            t_film = std::max(t_film, t);
            return;
          }
        if (t_film + dt > t * (1 + 1e-12))
          return;
        step(dt);
      }
  }

  double
  PlateFilm::covered_area() const
  {
    std::size_t count = 0;
    for (unsigned int j = j0; j < j1; ++j)
      for (unsigned int i = i0; i < i1; ++i)
        {
          const std::size_t c = i + std::size_t(n) * j;
          if (foot[c] || rho[c] >= edge_density)
            ++count;
        }
    return count * dx * dx;
  }

  double
  PlateFilm::front_radius() const
  {
    return std::sqrt(covered_area() / dealii::numbers::PI);
  }

  double
  PlateFilm::density_at(const double x, const double y) const
  {
    const double fx = (x + L) / dx - 0.5, fy = (y + L) / dx - 0.5;
    const int    i = std::clamp(int(std::floor(fx)), 0, int(n) - 2);
    const int    j = std::clamp(int(std::floor(fy)), 0, int(n) - 2);
    const double s = std::clamp(fx - i, 0.0, 1.0),
                 r = std::clamp(fy - j, 0.0, 1.0);
    auto at        = [&](int a, int b) { return rho[a + std::size_t(n) * b]; };
    return (1 - s) * (1 - r) * at(i, j) + s * (1 - r) * at(i + 1, j) +
           (1 - s) * r * at(i, j + 1) + s * r * at(i + 1, j + 1);
  }

  double
  PlateFilm::signed_distance_at(const double x, const double y) const
  {
    const int i = std::clamp(int(std::floor((x + L) / dx)), 0, int(n) - 1);
    const int j = std::clamp(int(std::floor((y + L) / dx)), 0, int(n) - 1);
    return dist[i + std::size_t(n) * j];
  }

  double
  PlateFilm::front_along(const double x0,
                         const double y0,
                         const double ex,
                         const double ey) const
  {
    const double ds    = 0.25 * dx;
    double       found = 0, previous = density_at(x0, y0);
    for (double s = ds; s < 3 * L; s += ds)
      {
        const double x = x0 + s * ex, y = y0 + s * ey;
        if (std::abs(x) > L || std::abs(y) > L)
          break;
        const double r = density_at(x, y);
        if (previous >= edge_density && r < edge_density)
          found = s - ds + (previous - edge_density) / (previous - r) * ds;
        previous = r;
      }
    return found;
  }

} // namespace livebridge
