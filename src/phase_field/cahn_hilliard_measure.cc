/**
 * Cahn-Hilliard core, part 3: integrals (volume, energy, errors), shape
 * measures of the phi = 1/2 surface and graphical output.
 */
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/non_matching/fe_values.h>
#include <deal.II/non_matching/mesh_classifier.h>
#include <deal.II/non_matching/quadrature_generator.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <livebridge/observables.h>
#include <livebridge/output.h>
#include <livebridge/phase_field/cahn_hilliard.h>

#include <cmath>
#include <map>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    namespace
    {
      /**
       * psi = level - phi_h as a function of its own scalar space (the
       * space of phi, on the same mesh): the tissue region {phi_h > level}
       * is {psi < 0}, the form deal.II's immersed quadratures take.
       */
      template <int dim>
      struct TissueLevelSet
      {
        TissueLevelSet(const Triangulation<dim>            &triangulation,
                       const DoFHandler<dim>               &system_dofs,
                       const TrilinosWrappers::MPI::Vector &solution,
                       const double                         level,
                       const MPI_Comm                       communicator)
            : dofs(triangulation)
        {
          const FiniteElement<dim> &system_fe = system_dofs.get_fe();
          const FiniteElement<dim> &phi_fe    = system_fe.base_element(0);
          dofs.distribute_dofs(phi_fe);
          const IndexSet &owned = dofs.locally_owned_dofs();
          IndexSet        relevant;
          DoFTools::extract_locally_relevant_dofs(dofs, relevant);
          TrilinosWrappers::MPI::Vector owned_values(owned, communicator);
          std::vector<types::global_dof_index> system_indices(
            system_fe.n_dofs_per_cell()),
            phi_indices(phi_fe.n_dofs_per_cell());
          auto phi_cell = dofs.begin_active();
          for (const auto &cell : system_dofs.active_cell_iterators())
            {
              if (cell->is_locally_owned())
                {
                  cell->get_dof_indices(system_indices);
                  phi_cell->get_dof_indices(phi_indices);
                  for (unsigned int i = 0; i < system_fe.n_dofs_per_cell(); ++i)
                    {
                      const auto c = system_fe.system_to_component_index(i);
                      if (c.first == 0 &&
                          owned.is_element(phi_indices[c.second]))
                        owned_values[phi_indices[c.second]] =
                          level - solution[system_indices[i]];
                    }
                }
              ++phi_cell;
            }
          owned_values.compress(VectorOperation::insert);
          values.reinit(owned, relevant, communicator);
          values = owned_values;
        }

        DoFHandler<dim>               dofs;
        TrilinosWrappers::MPI::Vector values;
      };
    } // namespace

    template <int dim>
    double
    CahnHilliard<dim>::volume() const
    {
      const QGauss<dim>                quadrature(fe.degree + 1);
      FEValues<dim>                    fe_values(fe,
                              quadrature,
                              update_values | update_quadrature_points |
                                update_JxW_values);
      std::vector<double>              phi(quadrature.size());
      const FEValuesExtractors::Scalar phi_x(0);
      double                           V = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[phi_x].get_function_values(solution, phi);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              V += phi[q] * weight(fe_values.quadrature_point(q)) *
                   fe_values.JxW(q);
          }
      return geometric_factor() * Utilities::MPI::sum(V, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::tissue_region_volume() const
    {
      // deal.II's immersed quadratures (Saye's algorithm) integrate over the
      // region phi_h > level exactly up to the quadrature order on every cut
      // cell, so the measure does not depend on how the interface lies in
      // the mesh. Sampling phi on a sub-cell grid is biased by up to half a
      // sub-cell along a surface that follows mesh lines, such as a straight
      // bridge's free surface.
      const TissueLevelSet<dim>        level_set(triangulation,
                                          dof_handler,
                                          solution,
                                          0.5 * (settings.energy->c_alpha() +
                                                 settings.energy->c_beta()),
                                          mpi_communicator);
      NonMatching::MeshClassifier<dim> classifier(level_set.dofs,
                                                  level_set.values);
      classifier.reclassify();
      NonMatching::RegionUpdateFlags flags;
      flags.inside = update_quadrature_points | update_JxW_values;
      // NonMatching::FEValues keeps references to the collection
      const hp::FECollection<dim> phi_fe(level_set.dofs.get_fe());
      NonMatching::FEValues<dim>  region_values(phi_fe,
                                               QGauss<1>(fe.degree + 2),
                                               flags,
                                               classifier,
                                               level_set.dofs,
                                               level_set.values);
      double                      V = 0;
      for (const auto &cell : level_set.dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            region_values.reinit(cell);
            const auto &inside = region_values.get_inside_fe_values();
            if (inside)
              for (unsigned int q = 0; q < inside->n_quadrature_points; ++q)
                V += weight(inside->quadrature_point(q)) * inside->JxW(q);
          }
      return geometric_factor() * Utilities::MPI::sum(V, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::integrate_source(const std::vector<double> &source) const
    {
      if (source.empty())
        return 0.0;
      FEValues<dim>      fe_values(fe,
                              quadrature,
                              update_quadrature_points | update_JxW_values);
      const unsigned int nq    = quadrature.size();
      double             total = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            const std::size_t first = cell->active_cell_index() * nq;
            for (unsigned int q = 0; q < nq; ++q)
              total += source[first + q] *
                       weight(fe_values.quadrature_point(q)) * fe_values.JxW(q);
          }
      return geometric_factor() * Utilities::MPI::sum(total, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::energy() const
    {
      const QGauss<dim>                quadrature(fe.degree + 2);
      const QGauss<dim - 1>            face_quadrature(fe.degree + 2);
      FEValues<dim>                    fe_values(fe,
                              quadrature,
                              update_values | update_gradients |
                                update_quadrature_points | update_JxW_values);
      FEFaceValues<dim>                fe_face(fe,
                                face_quadrature,
                                update_values | update_quadrature_points |
                                  update_JxW_values);
      std::vector<double>              phi(quadrature.size());
      std::vector<Tensor<1, dim>>      grad(quadrature.size());
      std::vector<double>              fphi(face_quadrature.size());
      const FEValuesExtractors::Scalar phi_x(0);
      const FreeEnergy                &e     = *settings.energy;
      const double                     kappa = e.gradient_coefficient();
      double                           F     = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[phi_x].get_function_values(solution, phi);
            fe_values[phi_x].get_function_gradients(solution, grad);
            const FreeEnergy &e_cell = energy_on(cell);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                F +=
                  (e_cell.bulk(phi[q]) + 0.5 * kappa * grad[q].norm_square()) *
                  weight(fe_values.quadrature_point(q)) * fe_values.JxW(q);
              }
            if (e.has_wall_energy())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    (cell->face(f)->boundary_id() == boundary::bottom_plate ||
                     cell->face(f)->boundary_id() == boundary::top_plate))
                  {
                    fe_face.reinit(cell, f);
                    fe_face[phi_x].get_function_values(solution, fphi);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        F += e.wall(fphi[q]) *
                             weight(fe_face.quadrature_point(q)) *
                             fe_face.JxW(q);
                      }
                  }
          }
      return geometric_factor() * Utilities::MPI::sum(F, mpi_communicator);
    }

    namespace
    {
      /** Apply op(k, global index) to every owned DoF of phi. */
      template <int dim, typename Op>
      void
      for_owned_phi_dofs(const DoFHandler<dim> &dof,
                         const IndexSet        &owned,
                         Op                     op)
      {
        std::vector<bool>                    seen(owned.n_elements(), false);
        const auto                          &fe = dof.get_fe();
        std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
        for (const auto &cell : dof.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_indices(idx);
              for (unsigned int k = 0; k < idx.size(); ++k)
                if (owned.is_element(idx[k]) &&
                    fe.system_to_component_index(k).first == 0)
                  {
                    const auto local = owned.index_within_set(idx[k]);
                    if (!seen[local])
                      {
                        seen[local] = true;
                        op(idx[k]);
                      }
                  }
            }
      }
    } // namespace

    template <int dim>
    double
    CahnHilliard<dim>::max_change() const
    {
      double m = 0;
      for_owned_phi_dofs(dof_handler, locally_owned, [&](const auto i) {
        m = std::max(m, std::abs(solution[i] - old_solution[i]));
      });
      return Utilities::MPI::max(m, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::max_deviation_from(const Extrapolation &e) const
    {
      double m = 0;
      if (e.order == 2)
        {
          // Lagrange weights of t_n, t_{n-1}, t_{n-2} at t_{n+1}
          const double dt = e.dt, dt1 = e.dt1, dt2 = e.dt2;
          const double l0 = (dt + dt1) * (dt + dt1 + dt2) / (dt1 * (dt1 + dt2));
          const double l1 = -dt * (dt + dt1 + dt2) / (dt1 * dt2);
          const double l2 = dt * (dt + dt1) / ((dt1 + dt2) * dt2);
          for_owned_phi_dofs(dof_handler, locally_owned, [&](const auto i) {
            const double pred = l0 * old_solution[i] + l1 * older_solution[i] +
                                l2 * oldest_solution[i];
            m = std::max(m, std::abs(solution[i] - pred));
          });
        }
      else
        for_owned_phi_dofs(dof_handler, locally_owned, [&](const auto i) {
          const double pred =
            old_solution[i] +
            (e.order == 1 && has_older
               ? e.dt / e.dt1 * (old_solution[i] - older_solution[i])
               : 0.0);
          m = std::max(m, std::abs(solution[i] - pred));
        });
      return Utilities::MPI::max(m, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::l2_error(const Function<dim> &exact,
                                const unsigned int   component) const
    {
      const QGauss<dim>                quadrature(fe.degree + 2);
      FEValues<dim>                    fe_values(fe,
                              quadrature,
                              update_values | update_quadrature_points |
                                update_JxW_values);
      std::vector<double>              u(quadrature.size());
      const FEValuesExtractors::Scalar x(component);
      double                           e = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[x].get_function_values(solution, u);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const auto  &p = fe_values.quadrature_point(q);
                const double d = u[q] - exact.value(p);
                e += d * d * weight(p) * fe_values.JxW(q);
              }
          }
      return std::sqrt(Utilities::MPI::sum(e, mpi_communicator));
    }

    namespace
    {
      /** phi = 1/2 crossings in 2D: points and segments by marching squares
       *  on the (p+1)^2 support-point grid of each cell. */
      struct Contour2D
      {
        std::vector<std::array<double, 2>> points;
        std::vector<std::array<double, 4>> segments;
      };

      Contour2D
      extract_contour(const DoFHandler<2>                 &dof,
                      const TrilinosWrappers::MPI::Vector &u,
                      const double                         level)
      {
        Contour2D             c;
        const unsigned int    p = dof.get_fe().degree;
        std::vector<Point<2>> unit;
        for (unsigned int j = 0; j <= p; ++j)
          for (unsigned int i = 0; i <= p; ++i)
            unit.emplace_back(double(i) / p, double(j) / p);
        const Quadrature<2>              q(unit);
        FEValues<2>                      fe_values(dof.get_fe(),
                              q,
                              update_values | update_quadrature_points);
        std::vector<double>              v(unit.size());
        const FEValuesExtractors::Scalar phi_x(0);
        for (const auto &cell : dof.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fe_values.reinit(cell);
              fe_values[phi_x].get_function_values(u, v);
              for (unsigned int j = 0; j < p; ++j)
                for (unsigned int i = 0; i < p; ++i)
                  {
                    const unsigned int corner[4] = {j * (p + 1) + i,
                                                    j * (p + 1) + i + 1,
                                                    (j + 1) * (p + 1) + i + 1,
                                                    (j + 1) * (p + 1) + i};
                    std::vector<std::array<double, 2>> cross;
                    for (unsigned int e = 0; e < 4; ++e)
                      {
                        const unsigned int a = corner[e],
                                           b = corner[(e + 1) % 4];
                        const double fa = v[a] - level, fb = v[b] - level;
                        if ((fa < 0) != (fb < 0))
                          {
                            const double    t  = fa / (fa - fb);
                            const Point<2> &pa = fe_values.quadrature_point(a);
                            const Point<2> &pb = fe_values.quadrature_point(b);
                            const Point<2>  x  = pa + t * (pb - pa);
                            cross.push_back({x[0], x[1]});
                          }
                      }
                    for (const auto &x : cross)
                      c.points.push_back(x);
                    for (unsigned int k = 0; k + 1 < cross.size(); k += 2)
                      c.segments.push_back({cross[k][0],
                                            cross[k][1],
                                            cross[k + 1][0],
                                            cross[k + 1][1]});
                  }
            }
        return c;
      }

      std::vector<double>
      flatten(const std::vector<std::array<double, 2>> &a)
      {
        std::vector<double> f;
        for (const auto &x : a)
          f.insert(f.end(), x.begin(), x.end());
        return f;
      }
      std::vector<double>
      flatten(const std::vector<std::array<double, 4>> &a)
      {
        std::vector<double> f;
        for (const auto &x : a)
          f.insert(f.end(), x.begin(), x.end());
        return f;
      }

      /** Outermost r of the contour segments at height z (or none). */
      std::optional<double>
      radius_at(const std::vector<double> &seg, const double z)
      {
        std::optional<double> r;
        for (std::size_t k = 0; k + 3 < seg.size(); k += 4)
          {
            const double r0 = seg[k], z0 = seg[k + 1], r1 = seg[k + 2],
                         z1 = seg[k + 3];
            if ((z0 - z) * (z1 - z) <= 0 && z0 != z1)
              {
                const double x = r0 + (z - z0) / (z1 - z0) * (r1 - r0);
                r              = r ? std::max(*r, x) : x;
              }
          }
        return r;
      }
    } // namespace

    template <int dim>
    ShapeMeasures
    CahnHilliard<dim>::shape_measures() const
    {
      ShapeMeasures m;
      const double  level =
        0.5 * (settings.energy->c_alpha() + settings.energy->c_beta());
      const double b = settings.plate_gap;
      if constexpr (dim == 2)
        {
          const Contour2D     c = extract_contour(dof_handler, solution, level);
          std::vector<double> pts, seg;
          for (const auto &part :
               Utilities::MPI::all_gather(mpi_communicator, flatten(c.points)))
            pts.insert(pts.end(), part.begin(), part.end());
          for (const auto &part :
               Utilities::MPI::all_gather(mpi_communicator,
                                          flatten(c.segments)))
            seg.insert(seg.end(), part.begin(), part.end());
          for (std::size_t k = 0; k + 1 < pts.size(); k += 2)
            m.contour.push_back({pts[k], pts[k + 1]});
          // r is |x| in cartesian mode (the right half of a planar bridge)
          if (!settings.axisymmetric)
            {
              for (std::size_t k = 0; k < seg.size(); k += 2)
                seg[k] = std::abs(seg[k]);
              for (auto &x : m.contour)
                x[0] = std::abs(x[0]);
            }
          m.R1             = radius_at(seg, 0.0);
          const double tol = 1e-9 * b;
          for (const auto &x : m.contour)
            {
              if (x[1] >= b / 2 - tol)
                m.r_contact_top =
                  m.r_contact_top ? std::max(*m.r_contact_top, x[0]) : x[0];
              if (x[1] <= -b / 2 + tol)
                m.r_contact_bottom = m.r_contact_bottom
                                       ? std::max(*m.r_contact_bottom, x[0])
                                       : x[0];
            }
          // neck: smallest outermost radius over z (plates included); 0 when
          // the contour does not span the gap (pinched off, or a drop)
          const unsigned int    nz = 200;
          std::optional<double> neck;
          bool                  gap_level = false;
          for (unsigned int k = 0; k <= nz; ++k)
            {
              const double z = -b / 2 + b * (k == 0    ? 1e-6
                                             : k == nz ? 1 - 1e-6
                                                       : double(k) / nz);
              const auto   r = radius_at(seg, z);
              if (r)
                neck = neck ? std::min(*neck, *r) : *r;
              else
                gap_level = true;
            }
          if (neck && gap_level)
            neck = 0.0;
          m.R_neck = neck;
          if (settings.axisymmetric)
            {
              // trapezoid rule on nz2 intervals (the contour is smooth)
              const unsigned int nz2 = 400;
              double             V   = 0;
              for (unsigned int k = 0; k <= nz2; ++k)
                {
                  const double z = -b / 2 + b * (k == 0     ? 1e-9
                                                 : k == nz2 ? 1 - 1e-9
                                                            : double(k) / nz2);
                  const auto   r = radius_at(seg, z);
                  const double w = (k == 0 || k == nz2) ? 0.5 : 1.0;
                  if (r)
                    V += w * numbers::PI * *r * *r * b / nz2;
                }
              m.enclosed_volume = V;
            }
          if (m.R1 && *m.R1 > 0)
            {
              std::vector<std::array<double, 2>> mid;
              for (const auto &x : m.contour)
                if (std::abs(x[1]) <= 0.25 * b && x[0] > 0.5 * *m.R1)
                  mid.push_back(x);
              if (mid.size() >= 3)
                m.R2 = signed_meniscus_radius(mid, *m.R1);
            }
        }
      else
        {
          // 3D: radius of the disk of equal area, sqrt(area{phi > 1/2}/pi),
          // on every horizontal mesh plane (z = const faces, each counted
          // once from the cell above it; plates included). The area of a cut
          // face is integrated with an immersed quadrature over the part
          // where phi_h > 1/2, exact like the volume's (the indicator is
          // immune to the O(eps/R) shift of the bulk phases, unlike int phi).
          // Only planes whose faces tile the whole cross-section (total face
          // area that of the largest to 1e-3) count: R1 at z = 0 (needs an
          // even number of coarse layers), r_contact on the plates, R_neck
          // the smallest of all.
          const TissueLevelSet<dim> level_set(
            triangulation, dof_handler, solution, level, mpi_communicator);
          NonMatching::MeshClassifier<dim> classifier(level_set.dofs,
                                                      level_set.values);
          classifier.reclassify();
          const hp::QCollection<1> cut_q(QGauss<1>(fe.degree + 2));
          NonMatching::DiscreteFaceQuadratureGenerator<dim> cut_faces(
            cut_q, level_set.dofs, level_set.values);
          const FiniteElement<dim> &phi_fe = level_set.dofs.get_fe();
          const QGauss<dim - 1>     face_q(fe.degree + 2);
          // cubic mapping: faces on the curved wall follow the manifold, so
          // every full plane has the area pi R^2 whatever its refinement
          const MappingQ<dim> mapping(3);
          FEFaceValues<dim> fe_face(mapping, phi_fe, face_q, update_JxW_values);
          const auto        area = [](const FEFaceValues<dim> &values) {
            double A = 0;
            for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
              A += values.JxW(q);
            return A;
          };
          // key: z in units of 1e-8 b -> (face area, area with phi > 1/2)
          std::map<long long, std::array<double, 2>> planes;
          for (const auto &cell : level_set.dofs.active_cell_iterators())
            if (cell->is_locally_owned())
              for (const auto f : cell->face_indices())
                {
                  const auto   face = cell->face(f);
                  const double zf   = face->vertex(0)[dim - 1];
                  bool         flat = true;
                  for (const auto v : face->vertex_indices())
                    flat = flat &&
                           std::abs(face->vertex(v)[dim - 1] - zf) < 1e-9 * b;
                  if (!flat)
                    continue;
                  if (face->at_boundary()
                        ? (face->boundary_id() != boundary::top_plate &&
                           face->boundary_id() != boundary::bottom_plate)
                        : !(cell->center()[dim - 1] > zf))
                    continue;
                  fe_face.reinit(cell, f);
                  auto &a = planes[std::llround(zf / b * 1e8)];
                  a[0] += area(fe_face);
                  switch (classifier.location_to_level_set(cell, f))
                    {
                      case NonMatching::LocationToLevelSet::inside:
                        a[1] += area(fe_face);
                        break;
                      case NonMatching::LocationToLevelSet::intersected:
                        {
                          cut_faces.generate(cell, f);
                          const Quadrature<dim - 1> &inside =
                            cut_faces.get_inside_quadrature();
                          if (inside.size() > 0)
                            {
                              // the cubic mapping only where a wall face
                              // curves the cell: its set-up per point set is
                              // most of the cost of the measures
                              bool at_wall = false;
                              for (const auto g : cell->face_indices())
                                at_wall =
                                  at_wall || (cell->face(g)->at_boundary() &&
                                              cell->face(g)->boundary_id() ==
                                                boundary::outer_wall);
                              FEFaceValues<dim> cut(
                                at_wall
                                  ? static_cast<const Mapping<dim> &>(mapping)
                                  : StaticMappingQ1<dim>::mapping,
                                phi_fe,
                                inside,
                                update_JxW_values);
                              cut.reinit(cell, f);
                              a[1] += area(cut);
                            }
                          break;
                        }
                      default:
                        break;
                    }
                }
          std::vector<double> flat_planes;
          for (const auto &[key, a] : planes)
            flat_planes.insert(flat_planes.end(), {double(key), a[0], a[1]});
          std::map<long long, std::array<double, 2>> all;
          for (const auto &part :
               Utilities::MPI::all_gather(mpi_communicator, flat_planes))
            for (std::size_t k = 0; k + 2 < part.size(); k += 3)
              {
                auto &a = all[std::llround(part[k])];
                a[0] += part[k + 1];
                a[1] += part[k + 2];
              }
          double full = 0;
          for (const auto &[key, a] : all)
            full = std::max(full, a[0]);
          const auto radius = [](const double area) {
            return std::sqrt(std::max(0.0, area) / numbers::PI);
          };
          for (const auto &[key, a] : all)
            if (a[0] > full * (1 - 1e-3))
              {
                const double r = radius(a[1]);
                m.R_neck       = m.R_neck ? std::min(*m.R_neck, r) : r;
                if (key == 0 && a[1] > 0)
                  m.R1 = r;
                if (key == std::llround(0.5e8))
                  m.r_contact_top = r;
                if (key == std::llround(-0.5e8))
                  m.r_contact_bottom = r;
              }
        }
      return m;
    }

    template <int dim>
    void
    CahnHilliard<dim>::fill_data_out(
      DataOut<dim>                              &data_out,
      dealii::Vector<float>                     &rank,
      dealii::Vector<float>                     &level,
      const std::function<void(DataOut<dim> &)> &more) const
    {
      data_out.attach_dof_handler(dof_handler);
      data_out.add_data_vector(solution,
                               std::vector<std::string>{"phi", "mu"},
                               DataOut<dim>::type_dof_data);
      rank.reinit(triangulation.n_active_cells());
      level.reinit(triangulation.n_active_cells());
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            rank(cell->active_cell_index()) =
              triangulation.locally_owned_subdomain();
            level(cell->active_cell_index()) = cell->level();
          }
      data_out.add_data_vector(rank, "rank");
      data_out.add_data_vector(level, "level");
      if (more)
        more(data_out);
      data_out.build_patches(fe.degree);
    }

    template <int dim>
    std::string
    CahnHilliard<dim>::write_output(
      const std::string                         &directory,
      const unsigned int                         counter,
      const double                               time,
      const std::function<void(DataOut<dim> &)> &more) const
    {
      DataOut<dim>          data_out;
      dealii::Vector<float> rank, level;
      fill_data_out(data_out, rank, level, more);
      DataOutBase::VtkFlags flags;
      flags.time              = time;
      flags.compression_level = DataOutBase::VtkFlags::best_speed;
      data_out.set_flags(flags);
      return data_out.write_vtu_with_pvtu_record(
        directory + "/", "solution", counter, mpi_communicator, 4);
    }

    template <int dim>
    void
    CahnHilliard<dim>::write_hdf5_output(
      const std::string                         &directory,
      const unsigned int                         counter,
      const double                               time,
      std::vector<XDMFEntry>                    &entries,
      const std::function<void(DataOut<dim> &)> &more) const
    {
      DataOut<dim>          data_out;
      dealii::Vector<float> rank, level;
      fill_data_out(data_out, rank, level, more);
      // no merging of vertices: rank and level are cell data
      DataOutBase::DataOutFilter filter(
        DataOutBase::DataOutFilterFlags(false, true));
      data_out.write_filtered_data(filter);
      const std::string name =
        "solution_" + Utilities::int_to_string(counter, 4) + ".h5";
      // deal.II 9.4's HDF5 and XDMF writers fail on a rank without patches
      // (a rank that owns no cells): write on the ranks that have some, in
      // their own communicator, and hand the XDMF entry to every rank
      const bool         has_patches = !data_out.get_patches().empty();
      const unsigned int me =
        Utilities::MPI::this_mpi_process(mpi_communicator);
      MPI_Comm  writers;
      const int error = MPI_Comm_split(mpi_communicator,
                                       has_patches ? 0 : MPI_UNDEFINED,
                                       me,
                                       &writers);
      AssertThrowMPI(error);
      // the lowest rank with patches is rank 0 of the writers
      const unsigned int first_writer =
        Utilities::MPI::min(has_patches ? me : numbers::invalid_unsigned_int,
                            mpi_communicator);
      XDMFEntry entry;
      if (has_patches)
        {
          data_out.write_hdf5_parallel(filter, directory + "/" + name, writers);
          entry = data_out.create_xdmf_entry(filter, name, time, writers);
        }
      if (has_patches)
        Utilities::MPI::free_communicator(writers);
      entries.push_back(
        Utilities::MPI::broadcast(mpi_communicator, entry, first_writer));
      if (me == 0)
        write_xdmf(directory + "/solution.xdmf", entries, dim);
    }

    template class CahnHilliard<2>;
    template class CahnHilliard<3>;
  } // namespace phase_field
} // namespace livebridge
