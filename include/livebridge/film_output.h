#pragma once

#include <livebridge/film.h>
#include <livebridge/plate_film.h>

#include <ostream>

namespace livebridge
{
  /**
   * The radial film of one plate as a VTU line at the plate height @p z
   * [µm]: the nodes r_i at (r, z) (@p spacedim = 2) or (r, 0, z) (3), with
   * the point fields film_density (rho) and film_thickness_um (h rho, @p h
   * the monolayer thickness [µm]); @p t [h] is the file's time.
   */
  template <int spacedim>
  void
  write_radial_film_vtu(const RadialFilm &film,
                        double            z,
                        double            h,
                        double            t,
                        std::ostream     &out);

  /**
   * The plate film as a VTU plate surface at height @p z [µm]: the cell
   * centres of its grid cropped to the cells with rho > 0 (and one cell
   * beyond), with the fields of write_radial_film_vtu().
   */
  void
  write_plate_film_vtu(const PlateFilm &film,
                       double           z,
                       double           h,
                       double           t,
                       std::ostream    &out);
} // namespace livebridge
