/**
 * PlateFilm, part 2: the geometry of the foot and the front (distance
 * to the foot, Huygens reach, ray field) on the plate grid.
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

    /**
     * Squared distance transform of a sampled function in 1-D
     * (Felzenszwalb & Huttenlocher 2012): d(q) = min_p (q - p)^2 + f(p),
     * arg(q) the minimising p.
     */
    void
    distance_1d(const std::vector<double> &f,
                std::vector<double>       &d,
                std::vector<int>          &arg,
                std::vector<int>          &v,
                std::vector<double>       &z)
    {
      const int n       = f.size();
      int       k       = 0;
      v[0]              = 0;
      z[0]              = -far_away;
      z[1]              = far_away;
      auto intersection = [&](const int q, const int p) {
        return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) /
               (2.0 * q - 2.0 * p);
      };
      for (int q = 1; q < n; ++q)
        {
          // |s| <= far_away / 2 < far_away: k never drops below 0
          double s = intersection(q, v[k]);
          while (s <= z[k])
            s = intersection(q, v[--k]);
          ++k;
          v[k]     = q;
          z[k]     = s;
          z[k + 1] = far_away;
        }
      k = 0;
      for (int q = 0; q < n; ++q)
        {
          while (z[k + 1] < q)
            ++k;
          const double dq = q - v[k];
          d[q]            = dq * dq + f[v[k]];
          arg[q]          = v[k];
        }
    }

    /**
     * Feature transform on the window [x0, x1) x [y0, y1) of an n x n grid:
     * for every cell of the window (index (i - x0) + (x1 - x0) (j - y0))
     * the grid index of the nearest cell of the window (Euclidean, exact)
     * with source[c] set; -1 everywhere if there is none.
     */
    std::vector<int>
    nearest_source(const std::vector<char> &source,
                   const unsigned int       n,
                   const unsigned int       x0,
                   const unsigned int       x1,
                   const unsigned int       y0,
                   const unsigned int       y1)
    {
      const unsigned int  nx = x1 - x0, ny = y1 - y0;
      const std::size_t   M = std::size_t(nx) * ny;
      std::vector<double> g(M);
      std::vector<int>    row(M), nearest(M, -1);
      bool                any = false;
      for (unsigned int j = y0; j < y1 && !any; ++j)
        for (unsigned int i = x0; i < x1 && !any; ++i)
          any = source[i + std::size_t(n) * j];
      if (!any)
        return nearest;
      const unsigned int  m = std::max(nx, ny);
      std::vector<double> f(m), d(m), z(m + 1);
      std::vector<int>    v(m), arg(m);
      f.resize(ny);
      d.resize(ny);
      arg.resize(ny);
      for (unsigned int i = 0; i < nx; ++i) // columns: nearest source row
        {
          for (unsigned int j = 0; j < ny; ++j)
            f[j] =
              source[(x0 + i) + std::size_t(n) * (y0 + j)] ? 0.0 : far_away;
          distance_1d(f, d, arg, v, z);
          for (unsigned int j = 0; j < ny; ++j)
            {
              g[i + std::size_t(nx) * j]   = d[j];
              row[i + std::size_t(nx) * j] = arg[j];
            }
        }
      f.resize(nx);
      d.resize(nx);
      arg.resize(nx);
      for (unsigned int j = 0; j < ny; ++j) // rows: nearest column
        {
          for (unsigned int i = 0; i < nx; ++i)
            f[i] = g[i + std::size_t(nx) * j];
          distance_1d(f, d, arg, v, z);
          for (unsigned int i = 0; i < nx; ++i)
            nearest[i + std::size_t(nx) * j] =
              (x0 + arg[i]) + n * (y0 + row[arg[i] + std::size_t(nx) * j]);
        }
      return nearest;
    }
  } // namespace

  void
  PlateFilm::update_geometry(const bool whole_grid)
  {
    const std::size_t N  = rho.size();
    const int         nn = n;
    // The window of cells updated: the whole grid, or the active cells and
    // a margin (set_root decides when the reach beyond can change)
    const auto window = whole_grid ? std::array<unsigned int, 4>{{0, n, 0, n}}
                                   : active_bounds(window_margin);
    const int  wx0 = window[0], wx1 = window[1], wy0 = window[2],
              wy1 = window[3], wnx = wx1 - wx0;
    geometry_window = window;
    geometry_travel = travel;
    // The foot's edge as a smooth curve: the edge cells (foot cells with a
    // bare neighbour) carry the outward normal of the foot indicator
    // smoothed by a Gaussian (sigma 1.5 cells) and the point where the
    // smoothed indicator is 1/2. Distances and rays are taken to these
    // points, not to the cell centres: a staircase of centres sends the
    // film out in parallel strips from its flat steps and fans from its
    // corners, and overestimates the edge's length by up to sqrt 2.
    std::vector<char> edge(N, 0);
    for (int j = wy0; j < wy1; ++j)
      for (int i = wx0; i < wx1; ++i)
        {
          const std::size_t c = i + std::size_t(n) * j;
          if (!foot[c])
            continue;
          for (const auto &o : {std::array<int, 2>{{1, 0}},
                                std::array<int, 2>{{-1, 0}},
                                std::array<int, 2>{{0, 1}},
                                std::array<int, 2>{{0, -1}}})
            {
              const int a = i + o[0], b = j + o[1];
              if (a >= 0 && b >= 0 && a < nn && b < nn &&
                  !foot[a + std::size_t(n) * b])
                edge[c] = 1;
            }
        }
    const std::vector<int> nearest =
      nearest_source(edge, n, wx0, wx1, wy0, wy1);
    if (nearest[0] < 0)
      {
        // no foot: no rays, no reach
        std::fill(dist.begin(), dist.end(), float(far_away));
        std::fill(ex_face.begin(), ex_face.end(), 0.0f);
        std::fill(ey_face.begin(), ey_face.end(), 0.0f);
      }
    else
      {
        std::vector<int>                   id(N, -1);
        std::vector<std::array<double, 4>> points; // q_x, q_y, n_x, n_y
        std::vector<double>                lengths;
        const int                          r      = 3;
        const double                       sigma2 = 1.5 * 1.5;
        for (int j = wy0; j < wy1; ++j)
          for (int i = wx0; i < wx1; ++i)
            {
              const std::size_t c = i + std::size_t(n) * j;
              if (!edge[c])
                continue;
              double S = 0, gx = 0, gy = 0, Z = 0;
              for (int b = -r; b <= r; ++b)
                for (int a = -r; a <= r; ++a)
                  {
                    const double G = std::exp(-(a * a + b * b) / (2 * sigma2));
                    Z += G;
                    const int ia = i + a, jb = j + b;
                    if (ia < 0 || jb < 0 || ia >= nn || jb >= nn ||
                        !foot[ia + std::size_t(n) * jb])
                      continue;
                    S += G;
                    gx += a / sigma2 * G;
                    gy += b / sigma2 * G;
                  }
              S /= Z;
              gx /= Z;
              gy /= Z;
              const double g = std::hypot(gx, gy);
              const auto   x = cell_centre(i, j);
              // outward normal -grad S / |grad S|
              const double ux = g > 1e-12 ? -gx / g : 0.0;
              const double uy = g > 1e-12 ? -gy / g : 0.0;
              const double shift =
                g > 1e-12 ? std::clamp((S - 0.5) / g, -1.5, 1.5) : 0.0;
              // length of edge this point stands for: its bare faces
              // projected on the normal
              double ds = 0;
              if (i + 1 >= nn || !foot[c + 1])
                ds += std::abs(ux);
              if (i == 0 || !foot[c - 1])
                ds += std::abs(ux);
              if (j + 1 >= nn || !foot[c + n])
                ds += std::abs(uy);
              if (j == 0 || !foot[c - n])
                ds += std::abs(uy);
              id[c] = points.size();
              points.push_back(
                {{x[0] + shift * dx * ux, x[1] + shift * dx * uy, ux, uy}});
              lengths.push_back(ds * dx);
            }
        // Ray directions: the field E(x) = sum_p ds_p (x - q_p) / |x - q_p|^2
        // of the edge as a uniform line charge (the gradient of a
        // logarithmic potential). It is exactly radial outside a round foot,
        // smooth, and its field lines fill the whole plate: rays along
        // grad d of a polygonal or staircase foot leave its flat sides as
        // parallel strips that keep density 1 and leave the fans from its
        // corners empty (a corner emits no flux). Evaluated exactly near the
        // foot and interpolated from every 4th cell further out.
        auto field = [&](const double x, const double y) {
          double Ex = 0, Ey = 0;
          for (std::size_t k = 0; k < points.size(); ++k)
            {
              const double rx = x - points[k][0], ry = y - points[k][1];
              const double r2 = std::max(rx * rx + ry * ry, 1e-6 * dx * dx);
              Ex += lengths[k] * rx / r2;
              Ey += lengths[k] * ry / r2;
            }
          const double l = std::hypot(Ex, Ey);
          return l > 0 ? std::array<double, 2>{{Ex / l, Ey / l}}
                       : std::array<double, 2>{{0.0, 0.0}};
        };
        const int K   = 4;
        const int ncx = (wx1 - wx0 - 1) / K + 2, ncy = (wy1 - wy0 - 1) / K + 2;
        std::vector<std::array<double, 2>> coarse(std::size_t(ncx) * ncy);
        auto                               node_x = [&](const int a) {
          return std::min(wx0 + a * K, wx1 - 1);
        };
        auto node_y = [&](const int b) {
          return std::min(wy0 + b * K, wy1 - 1);
        };
        for (int b = 0; b < ncy; ++b)
          for (int a = 0; a < ncx; ++a)
            {
              const auto x = cell_centre(node_x(a), node_y(b));
              coarse[a + std::size_t(ncx) * b] = field(x[0], x[1]);
            }
        std::vector<float> ex_cell(N), ey_cell(N);
        for (int j = wy0; j < wy1; ++j)
          for (int i = wx0; i < wx1; ++i)
            {
              const std::size_t c = i + std::size_t(n) * j;
              // the nearest edge point among the edge cells about the
              // nearest edge cell
              const int  p  = nearest[(i - wx0) + std::size_t(wnx) * (j - wy0)];
              const int  pi = p % nn, pj = p / nn;
              const auto x    = cell_centre(i, j);
              double     best = far_away;
              int        q    = -1;
              for (int b = std::max(0, pj - 2); b <= std::min(nn - 1, pj + 2);
                   ++b)
                for (int a = std::max(0, pi - 2); a <= std::min(nn - 1, pi + 2);
                     ++a)
                  {
                    const int k = id[a + std::size_t(n) * b];
                    if (k < 0)
                      continue;
                    const double d2 = std::pow(x[0] - points[k][0], 2) +
                                      std::pow(x[1] - points[k][1], 2);
                    if (d2 < best)
                      {
                        best = d2;
                        q    = k;
                      }
                  }
              const auto  &e = points[q];
              const double d = std::sqrt(best);
              dist[c]        = foot[c] ? -d : d;
              // Huygens: the front from this foot reaches the cell after a
              // further travel of max(d, 0)
              reach[c] =
                std::min<float>(reach[c], (foot[c] ? 0.0 : d) + travel);
              // ray: the edge's normal under the foot and up to one cell
              // out, blending into the field E over the next two cells
              std::array<double, 2> E;
              if (d < 8 * K * dx)
                E = field(x[0], x[1]);
              else
                {
                  const int    a = std::min((i - wx0) / K, ncx - 2);
                  const int    b = std::min((j - wy0) / K, ncy - 2);
                  const double sa =
                    std::clamp(double(i - node_x(a)) /
                                 std::max(1, node_x(a + 1) - node_x(a)),
                               0.0,
                               1.0);
                  const double sb =
                    std::clamp(double(j - node_y(b)) /
                                 std::max(1, node_y(b + 1) - node_y(b)),
                               0.0,
                               1.0);
                  for (unsigned int k = 0; k < 2; ++k)
                    E[k] = (1 - sa) * (1 - sb) * coarse[a + ncx * b][k] +
                           sa * (1 - sb) * coarse[a + 1 + ncx * b][k] +
                           (1 - sa) * sb * coarse[a + ncx * (b + 1)][k] +
                           sa * sb * coarse[a + 1 + ncx * (b + 1)][k];
                }
              const double w =
                foot[c] ? 0.0 : std::clamp((d - dx) / (2 * dx), 0.0, 1.0);
              const double vx = (1 - w) * e[2] + w * E[0];
              const double vy = (1 - w) * e[3] + w * E[1];
              const double l  = std::hypot(vx, vy);
              ex_cell[c]      = l > 1e-12 ? vx / l : e[2];
              ey_cell[c]      = l > 1e-12 ? vy / l : e[3];
            }
        // normal components on the faces of the mean of the two cells' rays
        auto unit = [](const double normal, const double transverse) {
          const double g = std::hypot(normal, transverse);
          return g > 1e-6 ? float(normal / g) : 0.0f;
        };
        for (int j = wy0; j < wy1; ++j)
          for (int i = wx0 + 1; i < wx1; ++i) // between (i-1, j) and (i, j)
            {
              const std::size_t a = (i - 1) + std::size_t(n) * j, b = a + 1;
              ex_face[i + std::size_t(n + 1) * j] =
                unit(ex_cell[a] + ex_cell[b], ey_cell[a] + ey_cell[b]);
            }
        for (int j = wy0 + 1; j < wy1; ++j) // between (i, j-1) and (i, j)
          for (int i = wx0; i < wx1; ++i)
            {
              const std::size_t a = i + std::size_t(n) * (j - 1), b = a + n;
              ey_face[i + std::size_t(n) * j] =
                unit(ey_cell[a] + ey_cell[b], ex_cell[a] + ex_cell[b]);
            }
      }
    // the cells that may change: all reached ones and a margin
    const auto box = active_bounds(2);
    i0             = box[0];
    i1             = box[1];
    j0             = box[2];
    j1             = box[3];
  }
} // namespace livebridge
