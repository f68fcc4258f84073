/**
 * The films on the plates as their own VTU series: one structured patch per
 * film, written by deal.II's DataOutBase.
 */
#include <deal.II/base/data_out_base.h>

#include <livebridge/film_output.h>

#include <algorithm>

namespace livebridge
{
  using namespace dealii;

  namespace
  {
    const std::vector<std::string> film_fields = {"film_density",
                                                  "film_thickness_um"};

    template <int dim, int spacedim>
    void
    write_patch(const DataOutBase::Patch<dim, spacedim> &patch,
                const double                             t,
                std::ostream                            &out)
    {
      DataOutBase::VtkFlags flags;
      flags.time              = t;
      flags.compression_level = DataOutBase::VtkFlags::best_speed;
      DataOutBase::write_vtu(
        std::vector<DataOutBase::Patch<dim, spacedim>>{patch},
        film_fields,
        {},
        flags,
        out);
    }
  } // namespace

  template <int spacedim>
  void
  write_radial_film_vtu(const RadialFilm &film,
                        const double      z,
                        const double      h,
                        const double      t,
                        std::ostream     &out)
  {
    const auto &r   = film.nodes();
    const auto &rho = film.densities();
    const auto  at  = [z](const double x) {
      Point<spacedim> p;
      p[0]            = x;
      p[spacedim - 1] = z;
      return p;
    };
    DataOutBase::Patch<1, spacedim> patch;
    patch.reference_cell = ReferenceCells::get_hypercube<1>();
    patch.vertices[0]    = at(r.front());
    patch.vertices[1]    = at(r.back());
    patch.n_subdivisions = r.size() - 1;
    patch.data.reinit(film_fields.size(), r.size());
    for (std::size_t i = 0; i < r.size(); ++i)
      {
        patch.data(0, i) = rho[i];
        patch.data(1, i) = h * rho[i];
      }
    write_patch(patch, t, out);
  }

  void
  write_plate_film_vtu(const PlateFilm &film,
                       const double     z,
                       const double     h,
                       const double     t,
                       std::ostream    &out)
  {
    const unsigned int n  = film.n_cells_per_side();
    unsigned int       i0 = n, i1 = 0, j0 = n, j1 = 0;
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i)
        if (film.density(i, j) > 0)
          {
            i0 = std::min(i0, i);
            i1 = std::max(i1, i);
            j0 = std::min(j0, j);
            j1 = std::max(j1, j);
          }
    if (i0 > i1)
      // an empty film: the whole grid
      i0 = j0 = 0, i1 = j1 = n - 1;
    i0 = i0 > 0 ? i0 - 1 : 0;
    j0 = j0 > 0 ? j0 - 1 : 0;
    i1 = std::min(i1 + 1, n - 1);
    j1 = std::min(j1 + 1, n - 1);
    // at least one cell across
    if (i1 == i0)
      i1 < n - 1 ? ++i1 : --i0;
    if (j1 == j0)
      j1 < n - 1 ? ++j1 : --j0;
    const auto corner = [&](const unsigned int i, const unsigned int j) {
      const auto c = film.cell_centre(i, j);
      return Point<3>(c[0], c[1], z);
    };
    // a structured patch is square: as many subdivisions both ways
    const unsigned int m = std::max(i1 - i0, j1 - j0);
    i1 = i0 + m, j1 = j0 + m;
    if (i1 > n - 1 || j1 > n - 1)
      {
        // the square runs off the grid: shift it back inside
        const unsigned int si = i1 > n - 1 ? i1 - (n - 1) : 0;
        const unsigned int sj = j1 > n - 1 ? j1 - (n - 1) : 0;
        i0 -= si, i1 -= si, j0 -= sj, j1 -= sj;
      }
    DataOutBase::Patch<2, 3> patch;
    patch.reference_cell = ReferenceCells::get_hypercube<2>();
    patch.vertices[0]    = corner(i0, j0);
    patch.vertices[1]    = corner(i1, j0);
    patch.vertices[2]    = corner(i0, j1);
    patch.vertices[3]    = corner(i1, j1);
    patch.n_subdivisions = m;
    patch.data.reinit(film_fields.size(), std::size_t(m + 1) * (m + 1));
    for (unsigned int j = 0; j <= m; ++j)
      for (unsigned int i = 0; i <= m; ++i)
        {
          const double      rho = film.density(i0 + i, j0 + j);
          const std::size_t k   = i + std::size_t(m + 1) * j;
          patch.data(0, k)      = rho;
          patch.data(1, k)      = h * rho;
        }
    write_patch(patch, t, out);
  }

  template void
  write_radial_film_vtu<2>(const RadialFilm &,
                           double,
                           double,
                           double,
                           std::ostream &);
  template void
  write_radial_film_vtu<3>(const RadialFilm &,
                           double,
                           double,
                           double,
                           std::ostream &);
} // namespace livebridge
