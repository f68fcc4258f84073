/**
 * The spreading films on the plates as a coupling term of the living
 * bridge: films rooted at the feet, their sinks in the bulk.
 */
#include <deal.II/base/numbers.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <livebridge/film_output.h>
#include <livebridge/film_sink.h>
#include <livebridge/output.h>
#include <livebridge/serialization.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace livebridge
{
  using namespace dealii;

  namespace
  {
    /** Distance from the axis: r in (r,z), |x| in a planar slab, 3D radius. */
    template <int dim>
    double
    radial_coordinate(const Point<dim> &x)
    {
      if constexpr (dim == 3)
        return std::hypot(x[0], x[1]);
      else
        return std::abs(x[0]);
    }

    /** to = from (RadialFilm is copyable, not assignable). */
    template <typename Track>
    void
    copy_films(const std::array<std::optional<Track>, 2> &from,
               std::array<std::optional<Track>, 2>       &to)
    {
      for (unsigned int k = 0; k < 2; ++k)
        {
          to[k].reset();
          if (from[k])
            to[k].emplace(*from[k]);
        }
    }
  } // namespace

  template <int dim>
  FilmSink<dim>::FilmSink(const SceneParameters          &p,
                          phase_field::CahnHilliard<dim> &ch)
      : parameters(p)
      , ch(ch)
      , planar_film(dim == 3 && p.film.plate_film == "planar")
  {
  }

  template <int dim>
  void
  FilmSink<dim>::FilmTrack::advance_past(const double             t,
                                         const double             r_root,
                                         const BiologyParameters &bio,
                                         const double             dr)
  {
    while (t1() < t * (1 - 1e-12))
      {
        t0             = t1();
        inflow0        = root_inflow();
        volume0        = volume();
        grown0         = grown();
        front0         = front_radius();
        const double v = bio.spreading_velocity_at(time());
        if (!(v > 0))
          throw std::runtime_error("film: the spreading velocity must be > 0");
        if (radial)
          radial->advance_to(radial->time() + dr / v, r_root);
        else
          {
            // keep where the film took its volume in its last step: the
            // sink's pattern along the foot's edge
            planar->clear_taken();
            planar->advance_to(planar->time() + planar->step_duration(), foot);
          }
      }
  }

  template <int dim>
  double
  FilmSink<dim>::FilmTrack::at(const double t,
                               const double previous,
                               const double now) const
  {
    const double t_now = t1();
    if (t >= t_now || t_now <= t0)
      return now;
    const double s = std::max(0.0, (t - t0) / (t_now - t0));
    return previous + s * (now - previous);
  }

  template <int dim>
  void
  FilmSink<dim>::add_film_sink(const unsigned int   plate,
                               const double         contact_radius,
                               const double         rate,
                               std::vector<double> &source,
                               const PlateFilm     *plate_film) const
  {
    if (rate == 0)
      return;
    const auto         &dofs = ch.get_dof_handler();
    const auto         &q    = ch.cell_quadrature();
    const unsigned int  nq   = q.size();
    FEValues<dim>       fv(dofs.get_fe(),
                     q,
                     update_values | update_quadrature_points |
                       update_JxW_values);
    std::vector<double> phi(nq);
    const double        b    = ch.plate_gap();
    const double        z_pl = plate == 0 ? -b / 2 : b / 2;
    const bool          axi  = parameters.geometry.axisymmetric();
    double              h    = parameters.biology.film_thickness;
    if (contact_radius < 0)
      {
        // no foot: reach from the plate to the nearest tissue, and h beyond
        double nearest = std::numeric_limits<double>::max();
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fv.reinit(cell);
              fv[FEValuesExtractors::Scalar(0)].get_function_values(
                ch.current_solution(), phi);
              for (unsigned int k = 0; k < nq; ++k)
                if (phi[k] > 0.5)
                  nearest =
                    std::min(nearest,
                             std::abs(fv.quadrature_point(k)[dim - 1] - z_pl));
            }
        nearest = Utilities::MPI::min(nearest, ch.communicator());
        if (nearest < b)
          h += nearest;
      }
    std::vector<double> band(source.size(), 0.0);
    double              total = 0;
    // plate film: weight the band by where the film took its volume in its
    // last step, smoothed over 3h along the plate (the positive part: film
    // a foot covers goes back to the bridge wherever it is)
    std::vector<std::array<double, 3>> taken;
    if (plate_film)
      for (const auto &[c, volume] : plate_film->taken())
        if (volume > 0)
          {
            const unsigned int n = plate_film->n_cells_per_side();
            const auto         x = plate_film->cell_centre(c % n, c / n);
            taken.push_back({{x[0], x[1], volume}});
          }
    std::vector<double> local_band(taken.empty() ? 0 : source.size(), 0.0);
    double              local_total = 0;
    const double        reach       = 3 * h;
    // band: within h of the plate, tapering over h inside the foot's edge,
    // weighted by the tissue fraction (only tissue leaves)
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv[FEValuesExtractors::Scalar(0)].get_function_values(
            ch.current_solution(), phi);
          const std::size_t first = cell->active_cell_index() * nq;
          for (unsigned int k = 0; k < nq; ++k)
            {
              const Point<dim> &x = fv.quadrature_point(k);
              const double      d = std::abs(x[dim - 1] - z_pl);
              if (d >= h)
                continue;
              // distance outside the foot's edge: r - r_c, or the plate
              // film's signed distance to its foot
              const double outside =
                plate_film
                  ? plate_film->signed_distance_at(x[0], x[dim == 3 ? 1 : 0])
                  : radial_coordinate(x) - contact_radius;
              // contact_radius < 0: anywhere along the plate
              const double in_r =
                contact_radius < 0
                  ? 1.0
                  : std::clamp((outside + 2 * h) / h, 0.0, 1.0);
              const double w =
                std::clamp(phi[k], 0.0, 1.0) * (1 - d / h) * in_r;
              band[first + k] = w;
              total += w * (axi ? x[0] : 1.0) * fv.JxW(k);
              if (!taken.empty() && w > 0)
                {
                  double T = 0;
                  for (const auto &p : taken)
                    {
                      const double r = std::hypot(x[0] - p[0], x[1] - p[1]);
                      if (r < reach)
                        T += p[2] * (1 - r / reach);
                    }
                  local_band[first + k] = w * T;
                  local_total += w * T * fv.JxW(k);
                }
            }
        }
    total = Utilities::MPI::sum(total, ch.communicator()) *
            (axi ? 2 * numbers::PI : 1.0);
    if (!taken.empty() &&
        (local_total = Utilities::MPI::sum(local_total, ch.communicator())) > 0)
      {
        for (std::size_t k = 0; k < source.size(); ++k)
          source[k] -= rate * local_band[k] / local_total;
        return;
      }
    if (!(total > 0) && contact_radius >= 0)
      {
        // no tissue in the band: take it from the tissue near the plate
        add_film_sink(plate, -1.0, rate, source);
        return;
      }
    if (!(total > 0))
      throw std::runtime_error("film: no tissue at the foot of plate " +
                               std::to_string(plate) + " to feed the film");
    for (std::size_t k = 0; k < source.size(); ++k)
      source[k] -= rate * band[k] / total;
  }

  template <int dim>
  double
  FilmSink<dim>::plate_extent() const
  {
    double r = 0;
    for (const auto &cell : ch.get_triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              (cell->face(f)->boundary_id() ==
                 phase_field::boundary::bottom_plate ||
               cell->face(f)->boundary_id() ==
                 phase_field::boundary::top_plate))
            for (const auto v : cell->face(f)->vertex_indices())
              r = std::max(r, radial_coordinate(cell->face(f)->vertex(v)));
    return Utilities::MPI::max(r, ch.communicator());
  }

  template <int dim>
  PlateFilm::Foot
  FilmSink<dim>::sample_foot(const unsigned int plate,
                             const unsigned int n,
                             const double       dx) const
  {
    PlateFilm::Foot foot(std::size_t(n) * n, 0);
    if constexpr (dim == 3)
      {
        const types::boundary_id id = plate == 0
                                        ? phase_field::boundary::bottom_plate
                                        : phase_field::boundary::top_plate;
        const double             L  = 0.5 * n * dx;
        // only the window of the grid that the plate mesh covers
        const double       E  = plate_extent();
        const unsigned int lo = std::max(0.0, std::floor((L - E) / dx) - 1);
        const unsigned int hi =
          std::min<double>(n, std::ceil((L + E) / dx) + 1);
        const unsigned int  m = hi > lo ? hi - lo : 0;
        std::vector<double> phi_max(std::size_t(m) * m, -1e300);
        const auto         &dofs    = ch.get_dof_handler();
        const auto         &fe      = dofs.get_fe();
        const auto         &mapping = StaticMappingQ1<dim>::mapping;
        Vector<double>      local(fe.dofs_per_cell);
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const auto f : cell->face_indices())
              {
                const auto face = cell->face(f);
                if (!face->at_boundary() || face->boundary_id() != id)
                  continue;
                double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, z = 0;
                for (const auto v : face->vertex_indices())
                  {
                    const Point<dim> &p = face->vertex(v);
                    x0                  = std::min(x0, p[0]);
                    x1                  = std::max(x1, p[0]);
                    y0                  = std::min(y0, p[1]);
                    y1                  = std::max(y1, p[1]);
                    z += p[2] / face->n_vertices();
                  }
                const int i0 =
                  std::max<int>(lo, std::ceil((x0 + L) / dx - 0.5));
                const int i1 =
                  std::min<int>(hi - 1, std::floor((x1 + L) / dx - 0.5));
                const int j0 =
                  std::max<int>(lo, std::ceil((y0 + L) / dx - 0.5));
                const int j1 =
                  std::min<int>(hi - 1, std::floor((y1 + L) / dx - 0.5));
                if (i0 > i1 || j0 > j1)
                  continue;
                cell->get_dof_values(ch.current_solution(), local);
                for (int j = j0; j <= j1; ++j)
                  for (int i = i0; i <= i1; ++i)
                    {
                      const Point<dim> p((i + 0.5) * dx - L,
                                         (j + 0.5) * dx - L,
                                         z);
                      Point<dim>       u;
                      try
                        {
                          u = mapping.transform_real_to_unit_cell(cell, p);
                        }
                      catch (
                        const typename Mapping<dim>::ExcTransformationFailed &)
                        {
                          continue;
                        }
                      if (!GeometryInfo<dim>::is_inside_unit_cell(u, 1e-9))
                        continue;
                      double phi = 0;
                      for (unsigned int k = 0; k < fe.dofs_per_cell; ++k)
                        if (fe.system_to_component_index(k).first == 0)
                          phi += local[k] * fe.shape_value(k, u);
                      double &w = phi_max[(i - lo) + std::size_t(m) * (j - lo)];
                      w         = std::max(w, phi);
                    }
              }
        Utilities::MPI::max(phi_max, ch.communicator(), phi_max);
        for (unsigned int j = 0; j < m; ++j)
          for (unsigned int i = 0; i < m; ++i)
            foot[(i + lo) + std::size_t(n) * (j + lo)] =
              phi_max[i + std::size_t(m) * j] > 0.5 ? 1 : 0;
      }
    else
      {
        (void)plate;
        (void)dx;
      }
    return foot;
  }

  template <int dim>
  void
  FilmSink<dim>::prepare(StepContext<dim> &step)
  {
    if (!step.for_output)
      {
        add_film_step(step);
        return;
      }
    const std::vector<double> before = step.source();
    add_film_step(step);
    const auto &after = step.source();
    output_sink.resize(after.size());
    for (std::size_t k = 0; k < after.size(); ++k)
      output_sink[k] = before[k] - after[k];
  }

  template <int dim>
  void
  FilmSink<dim>::add_output(DataOut<dim> &data_out, const StepContext<dim> &)
  {
    cell_sink = cell_means(ch, output_sink);
    data_out.add_data_vector(cell_sink,
                             "film_sink_per_h",
                             DataOut<dim>::type_cell_data);
  }

  template <int dim>
  std::vector<typename CouplingTerm<dim>::SeriesFile>
  FilmSink<dim>::write_series(const std::string &directory,
                              const unsigned int counter,
                              const double       t) const
  {
    std::vector<typename CouplingTerm<dim>::SeriesFile> files;
    const bool root = Utilities::MPI::this_mpi_process(ch.communicator()) == 0;
    const double                     h     = parameters.biology.film_thickness;
    const std::array<std::string, 2> names = {{"film_bottom", "film_top"}};
    for (unsigned int plate = 0; plate < 2; ++plate)
      {
        if (!films[plate])
          continue;
        char file[64];
        std::snprintf(
          file, sizeof(file), "%s_%04u.vtu", names[plate].c_str(), counter);
        files.push_back({names[plate], file});
        if (!root)
          continue;
        const double       z = (plate == 0 ? -0.5 : 0.5) * ch.plate_gap();
        const auto        &f = *films[plate];
        std::ostringstream vtu;
        if (f.radial)
          write_radial_film_vtu<dim>(*f.radial, z, h, t, vtu);
        else
          write_plate_film_vtu(*f.planar, z, h, t, vtu);
        write_file_atomically(directory + "/" + file, vtu.str());
      }
    return files;
  }

  template <int dim>
  void
  FilmSink<dim>::add_film_step(StepContext<dim> &step)
  {
    const double t  = step.t;
    const double dt = step.dt;
    step_end        = t + dt;
    step.source(); // the film draws on the source even where it is zero
    copy_films(films, saved_films);
    const phase_field::ShapeMeasures           m    = ch.shape_measures();
    const std::array<std::optional<double>, 2> feet = {m.r_contact_bottom,
                                                       m.r_contact_top};
    const auto                                &bio  = parameters.biology;
    const double                               v_max =
      std::max(bio.spreading_velocity, bio.early_spreading_velocity);
    const double dx = parameters.film.mesh_spacing;
    // 3D plate film: the grid covers the plate mesh and as far as the
    // film can go by the end time, like RadialFilm's r_max
    const double half_width =
      planar_film
        ? plate_extent() + v_max * (parameters.time.end_time - t) + 20 * dx
        : 0.0;
    for (unsigned int plate = 0; plate < 2; ++plate)
      {
        PlateFilm::Foot foot;
        bool            has_foot = feet[plate] && *feet[plate] > 0;
        if (planar_film)
          {
            const unsigned int n =
              films[plate] ? films[plate]->planar->n_cells_per_side()
                           : PlateFilm::cells_per_side(half_width, dx);
            foot = sample_foot(plate, n, dx);
            has_foot =
              std::find(foot.begin(), foot.end(), char(1)) != foot.end();
          }
        if (!has_foot)
          {
            // no foot: nothing feeds the film any more. The bulk still
            // owes the rest of the film's last step; take it from the
            // tissue near that plate and close the track. A radial film
            // then goes on unrooted (spreading and growing, no inflow).
            if (films[plate] && !films[plate]->detached)
              {
                auto &f = *films[plate];
                if (f.t1() > t)
                  {
                    // at the film's own inflow rate, over the rest of its
                    // step (a step cut short does not pay it faster)
                    const double end  = std::min(t + dt, f.t1());
                    const double owed = f.at(end, f.inflow0, f.root_inflow()) -
                                        f.at(t, f.inflow0, f.root_inflow());
                    add_film_sink(plate, -1.0, owed / dt, step.source());
                    if (end < f.t1() * (1 - 1e-12))
                      continue;
                    f.t0 = f.t1();
                  }
                if (f.radial)
                  {
                    f.radial->detach();
                    f.detached = true;
                  }
              }
            if (films[plate] && films[plate]->detached)
              films[plate]->advance_past(t + dt, 0.0, bio, dx);
            continue;
          }
        if (!films[plate])
          {
            FilmTrack track;
            if (planar_film)
              track.planar.emplace(bio, parameters.film, half_width, foot);
            else
              // the root may move out as far as the plate reaches, the
              // front v_max (end - t) beyond it
              track.radial.emplace(bio,
                                   parameters.film,
                                   *feet[plate],
                                   std::max(*feet[plate], plate_extent()) +
                                     v_max * (parameters.time.end_time - t) +
                                     20 * dx);
            films[plate].emplace(std::move(track));
            auto &f   = *films[plate];
            f.t_start = f.t0 = t;
            f.front0         = f.front_radius();
          }
        auto &f    = *films[plate];
        f.detached = false; // a foot (again): the film is rooted there
        if (planar_film)
          f.foot = std::move(foot);
        const double before = f.at(t, f.inflow0, f.root_inflow());
        f.advance_past(t + dt, planar_film ? 0.0 : *feet[plate], bio, dx);
        const double after = f.at(t + dt, f.inflow0, f.root_inflow());
        add_film_sink(plate,
                      planar_film ? 0.0 : *feet[plate],
                      (after - before) / dt,
                      step.source(),
                      planar_film ? &*f.planar : nullptr);
      }
  }

  template <int dim>
  void
  FilmSink<dim>::accept()
  {
    accepted_time = step_end;
  }

  template <int dim>
  void
  FilmSink<dim>::reject()
  {
    copy_films(saved_films, films);
  }

  template <int dim>
  void
  FilmSink<dim>::add_books(CouplingBooks &b) const
  {
    // film by film, in the order of the tissue budget
    for (const auto &f : films)
      if (f)
        {
          b.grown_volume += f->at(accepted_time, f->grown0, f->grown());
          b.film_volume += f->at(accepted_time, f->volume0, f->volume());
        }
    for (unsigned int plate = 0; plate < 2; ++plate)
      b.film_front[plate] = film_front(plate);
  }

  template <int dim>
  double
  FilmSink<dim>::grown_volume() const
  {
    double v = 0;
    for (const auto &f : films)
      if (f)
        v += f->at(accepted_time, f->grown0, f->grown());
    return v;
  }

  template <int dim>
  double
  FilmSink<dim>::film_volume() const
  {
    double v = 0;
    for (const auto &f : films)
      if (f)
        v += f->at(accepted_time, f->volume0, f->volume());
    return v;
  }

  template <int dim>
  std::optional<double>
  FilmSink<dim>::film_front(const unsigned int plate) const
  {
    if (!films[plate])
      return {};
    const auto &f = *films[plate];
    return f.at(accepted_time, f.front0, f.front_radius());
  }

  template <int dim>
  void
  FilmSink<dim>::save(CheckpointOut &ar) const
  {
    ar << accepted_time << step_end;
    for (const auto &track : films)
      {
        const int kind = !track ? 0 : track->radial ? 1 : 2;
        ar << kind;
        if (!track)
          continue;
        if (track->radial)
          ar << *track->radial;
        else
          ar << *track->planar;
        ar << track->foot << track->t_start << track->detached << track->t0
           << track->inflow0 << track->volume0 << track->grown0
           << track->front0;
      }
  }

  template <int dim>
  void
  FilmSink<dim>::load(CheckpointIn &ar)
  {
    ar >> accepted_time >> step_end;
    for (auto &track : films)
      {
        int kind = 0;
        ar >> kind;
        track.reset();
        if (kind == 0)
          continue;
        FilmTrack t;
        // made as the scene makes them, then overwritten by the saved state
        if (kind == 1)
          {
            t.radial.emplace(parameters.biology,
                             parameters.film,
                             0.0,
                             4 * parameters.film.mesh_spacing);
            ar >> *t.radial;
          }
        else
          {
            const double       dx = parameters.film.mesh_spacing;
            const unsigned int n  = PlateFilm::cells_per_side(10 * dx, dx);
            t.planar.emplace(parameters.biology,
                             parameters.film,
                             10 * dx,
                             PlateFilm::Foot(std::size_t(n) * n, 0));
            ar >> *t.planar;
          }
        ar >> t.foot >> t.t_start >> t.detached >> t.t0 >> t.inflow0 >>
          t.volume0 >> t.grown0 >> t.front0;
        track.emplace(std::move(t));
      }
    for (auto &track : saved_films)
      track.reset();
  }

  template class FilmSink<2>;
  template class FilmSink<3>;
} // namespace livebridge
