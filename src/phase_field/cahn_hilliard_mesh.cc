/**
 * Cahn-Hilliard core, part 1: mesh, DoFs, initial state and adaptation.
 */
#include <deal.II/base/numbers.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/numerics/vector_tools.h>

#include <livebridge/input_error.h>
#include <livebridge/phase_field/cahn_hilliard.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    template <int dim>
    CahnHilliard<dim>::CahnHilliard(const MPI_Comm              comm,
                                    const CahnHilliardSettings &s)
        : mpi_communicator(comm)
        , settings(s)
        // Only the 2:1 balance that p4est enforces globally: the other
        // smoothing flags act on each rank's part and make the mesh depend
        // on the partition (np = 2 must equal np = 1).
        , triangulation(comm,
                        Triangulation<dim>::limit_level_difference_at_vertices)
        , fe(FE_Q<dim>(s.degree), 2)
        , quadrature(s.degree + 2)
        , dof_handler(triangulation)
    {
    }

    namespace
    {
      /** GridGenerator colour ids of a rectangle -> LiveBridge ids. */
      void
      relabel_rectangle(Triangulation<2> &tria, const bool axisymmetric)
      {
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              switch (face->boundary_id())
                {
                  case 0:
                    face->set_boundary_id(axisymmetric ? boundary::axis
                                                       : boundary::outer_wall);
                    break;
                  case 1:
                    face->set_boundary_id(boundary::outer_wall);
                    break;
                  case 2:
                    face->set_boundary_id(boundary::bottom_plate);
                    break;
                  case 3:
                    face->set_boundary_id(boundary::top_plate);
                    break;
                  default:
                    break;
                }
      }

      void
      make_slab(parallel::distributed::Triangulation<2> &tria,
                const CahnHilliardSettings              &s)
      {
        const double       b = s.plate_gap, R = s.domain_radius;
        const unsigned int nz = s.coarse_cells_across_gap;
        const double       x0 = s.axisymmetric ? 0.0 : -R;
        const unsigned int nr =
          std::max(1u, (unsigned int)std::lround((R - x0) / (b / nz)));
        GridGenerator::subdivided_hyper_rectangle(
          tria, {nr, nz}, Point<2>(x0, -b / 2), Point<2>(R, b / 2), true);
        relabel_rectangle(tria, s.axisymmetric);
      }

      /** The longest edge of a cell. */
      template <typename CellIterator>
      double
      longest_edge(const CellIterator &cell)
      {
        double h = 0;
        for (const unsigned int l : cell->line_indices())
          h = std::max(h, cell->line(l)->diameter());
        return h;
      }

      /** Shortest and longest edge of the active cells. */
      std::pair<double, double>
      edge_range(const Triangulation<2> &tria)
      {
        double lo = std::numeric_limits<double>::max(), hi = 0;
        for (const auto &cell : tria.active_cell_iterators())
          for (const unsigned int l : cell->line_indices())
            {
              lo = std::min(lo, cell->line(l)->diameter());
              hi = std::max(hi, cell->line(l)->diameter());
            }
        return {lo, hi};
      }

      /** The cylinder r < R, |z| < b/2 as layers of a refined disk whose
       *  edges are about the layer height (the geometric mean of its
       *  shortest and longest edge within a factor sqrt 2 of it). */
      void
      make_cubic_cell_cylinder(Triangulation<3>           &tria,
                               const CahnHilliardSettings &s)
      {
        const unsigned int nz = s.coarse_cells_across_gap;
        const double       hz = s.plate_gap / nz;
        Triangulation<2>   disk;
        GridGenerator::hyper_ball_balanced(disk, Point<2>(), s.domain_radius);
        for (;;)
          {
            const auto [lo, hi] = edge_range(disk);
            // refining halves the geometric mean: stop where it is nearest
            if (std::sqrt(lo * hi) < std::sqrt(2.0) * hz)
              break;
            disk.refine_global(1);
          }
        Triangulation<2> flat;
        GridGenerator::flatten_triangulation(disk, flat);
        std::vector<double> z(nz + 1);
        for (unsigned int i = 0; i <= nz; ++i)
          z[i] = -s.plate_gap / 2 + i * hz;
        // the disk's boundary (id 0) becomes the wall, its bottom and top
        // layers get ids 1 and 2, as GridGenerator's cylinder has them
        GridGenerator::extrude_triangulation(flat, z, tria);
      }

      void
      make_slab(parallel::distributed::Triangulation<3> &tria,
                const CahnHilliardSettings              &s)
      {
        if (s.cubic_cylinder_cells)
          make_cubic_cell_cylinder(tria, s);
        else
          {
            // Cylinder along x, then rotated so that its axis is z.
            GridGenerator::subdivided_cylinder(tria,
                                               s.coarse_cells_across_gap,
                                               s.domain_radius,
                                               s.plate_gap / 2);
            GridTools::transform(
              [](const Point<3> &p) { return Point<3>(p[1], p[2], p[0]); },
              tria);
          }
        tria.set_all_manifold_ids(numbers::flat_manifold_id);
        for (const auto &cell : tria.active_cell_iterators())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              {
                const auto id = face->boundary_id();
                if (id == 0)
                  {
                    face->set_boundary_id(boundary::outer_wall);
                    face->set_all_manifold_ids(0);
                  }
                else if (id == 1)
                  face->set_boundary_id(boundary::bottom_plate);
                else if (id == 2)
                  face->set_boundary_id(boundary::top_plate);
              }
        tria.set_manifold(0, CylindricalManifold<3>(2));
      }
    } // namespace

    template <int dim>
    void
    CahnHilliard<dim>::make_mesh()
    {
      make_coarse_mesh();
      triangulation.refine_global(settings.min_level);
      setup_dofs();
    }

    template <int dim>
    void
    CahnHilliard<dim>::make_coarse_mesh()
    {
      triangulation.clear();
      if (!settings.mesh_file.empty())
        {
          std::ifstream in(settings.mesh_file);
          if (!in)
            throw InputError("parameter Mesh/File = " + settings.mesh_file +
                             ": cannot open the mesh file");
          GridIn<dim> grid_in(triangulation);
          grid_in.read_msh(in);
          if (dim == 3)
            {
              // gmsh meshes of the cylinder carry no manifold: the outer wall
              // is a cylinder about the z axis.
              for (const auto &cell : triangulation.active_cell_iterators())
                for (const auto &face : cell->face_iterators())
                  if (face->at_boundary() &&
                      face->boundary_id() == boundary::outer_wall)
                    face->set_all_manifold_ids(0);
              triangulation.set_manifold(0, CylindricalManifold<dim>(dim - 1));
            }
        }
      else
        make_slab(triangulation, settings);
    }

    template <int dim>
    void
    CahnHilliard<dim>::save_checkpoint(const std::string &slot)
    {
      parallel::distributed::SolutionTransfer<dim, Vector> transfer(
        dof_handler);
      const std::vector<const Vector *> states = {&solution,
                                                  &old_solution,
                                                  &older_solution,
                                                  &oldest_solution};
      transfer.prepare_for_serialization(states);
      triangulation.save(slot + "/mesh");
    }

    template <int dim>
    void
    CahnHilliard<dim>::load_checkpoint(const std::string &slot,
                                       const double       gap,
                                       const bool         history)
    {
      // the coarse mesh at the initial gap, the saved refinement, then the
      // plates where they were (the mesh stretched affinely in z)
      make_coarse_mesh();
      triangulation.load(slot + "/mesh");
      if (gap != settings.plate_gap)
        stretch_gap(gap);
      setup_dofs();
      parallel::distributed::SolutionTransfer<dim, Vector> transfer(
        dof_handler);
      std::vector<Vector>   owned(4, Vector(locally_owned, mpi_communicator));
      std::vector<Vector *> targets;
      for (auto &v : owned)
        targets.push_back(&v);
      transfer.deserialize(targets);
      Vector *states[4] = {&solution,
                           &old_solution,
                           &older_solution,
                           &oldest_solution};
      for (unsigned int k = 0; k < 4; ++k)
        {
          constraints.distribute(owned[k]);
          *states[k] = owned[k];
        }
      has_older = history;
    }

    template <int dim>
    void
    CahnHilliard<dim>::setup_dofs()
    {
      dof_handler.distribute_dofs(fe);
      locally_owned = dof_handler.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant);
      owned_dof_is_phi.assign(locally_owned.n_elements(), false);
      {
        std::vector<types::global_dof_index> idx(fe.n_dofs_per_cell());
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_indices(idx);
              for (unsigned int k = 0; k < idx.size(); ++k)
                if (locally_owned.is_element(idx[k]) &&
                    fe.system_to_component_index(k).first == 0)
                  owned_dof_is_phi[locally_owned.index_within_set(idx[k])] =
                    true;
            }
      }
      constraints.clear();
      constraints.reinit(locally_relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();

      TrilinosWrappers::SparsityPattern sp(locally_owned,
                                           locally_owned,
                                           locally_relevant,
                                           mpi_communicator);
      DoFTools::make_sparsity_pattern(dof_handler,
                                      sp,
                                      constraints,
                                      false,
                                      Utilities::MPI::this_mpi_process(
                                        mpi_communicator));
      sp.compress();
      system_matrix.reinit(sp);
      system_rhs.reinit(locally_owned, mpi_communicator);
      far_medium_cells.clear(); // a new mesh: chosen anew at the next use
      solution.reinit(locally_owned, locally_relevant, mpi_communicator);
      old_solution.reinit(locally_owned, locally_relevant, mpi_communicator);
      older_solution.reinit(locally_owned, locally_relevant, mpi_communicator);
      oldest_solution.reinit(locally_owned, locally_relevant, mpi_communicator);
      if (settings.linear_solver == "amg")
        {
          if (!block_preconditioner)
            block_preconditioner =
              std::make_unique<BlockPreconditioner<dim>>(triangulation,
                                                         settings.degree,
                                                         settings.axisymmetric);
          block_preconditioner->setup(dof_handler);
        }
    }

    namespace
    {
      /** (phi0, 0) as a two-component function. */
      template <int dim>
      class PhiOnly : public Function<dim>
      {
      public:
        PhiOnly(const Function<dim> &phi0)
            : Function<dim>(2)
            , phi0(phi0)
        {
        }
        double
        value(const Point<dim> &p, const unsigned int c) const override
        {
          return c == 0 ? phi0.value(p) : 0.0;
        }

      private:
        const Function<dim> &phi0;
      };
    } // namespace

    template <int dim>
    void
    CahnHilliard<dim>::set_initial_condition(const Function<dim> &phi0)
    {
      const PhiOnly<dim> f(phi0);
      const auto         interpolate = [&]() {
        Vector owned(locally_owned, mpi_communicator);
        VectorTools::interpolate(dof_handler, f, owned);
        constraints.distribute(owned);
        solution = owned;
        far_medium_cells.clear();
      };
      interpolate();
      for (unsigned int i = settings.min_level;
           i < settings.max_level + settings.plate_refinement_levels;
           ++i)
        {
          if (!mark_cells())
            break;
          triangulation.execute_coarsening_and_refinement();
          setup_dofs();
          interpolate();
        }
      old_solution = solution;
      has_older    = false;
    }

    template <int dim>
    bool
    CahnHilliard<dim>::mark_cells()
    {
      // Interface band: max over the cell's support points of the scaled
      // (phi-ca)(cb-phi), or phi - 1/2 changing sign over them; refine it to
      // max_level, coarsen the rest.
      const double ca             = settings.energy->c_alpha(),
                   cb             = settings.energy->c_beta();
      const double          scale = 1.0 / ((cb - ca) * (cb - ca));
      const Quadrature<dim> support(
        fe.base_element(0).get_unit_support_points());
      FEValues<dim>                    fe_values(fe, support, update_values);
      std::vector<double>              phi(support.size());
      const FEValuesExtractors::Scalar phi_x(0);
      bool                             changed = false;
      // a vertex of the cell within plate_refinement_distance of z = +-b/2
      const auto near_plate = [this](const auto &cell) {
        if (settings.plate_refinement_levels == 0)
          return false;
        for (const unsigned int v : cell->vertex_indices())
          if (0.5 * settings.plate_gap - std::abs(cell->vertex(v)[dim - 1]) <
              settings.plate_refinement_distance)
            return true;
        return false;
      };
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[phi_x].get_function_values(solution, phi);
            double band = 0, lo = phi[0], hi = phi[0];
            for (const double v : phi)
              {
                band = std::max(band, (v - ca) * (cb - v) * scale);
                lo   = std::min(lo, v);
                hi   = std::max(hi, v);
              }
            // A cell much wider than eps can have all its nodes in the bulk
            // phases while phi = 1/2 crosses it: refine it too.
            const double half = 0.5 * (ca + cb);
            const bool   in_band =
              band > settings.refinement_threshold || (lo < half && hi > half);
            const unsigned int level = cell->level();
            const unsigned int plate_levels =
              in_band && near_plate(cell) ? settings.plate_refinement_levels
                                          : 0;
            const unsigned int cap    = settings.max_level + plate_levels;
            unsigned int       target = cap;
            if (in_band && settings.interface_cell_size > 0)
              {
                // the level at which this cell's longest edge fits
                const double longest = longest_edge(cell);
                const double fit     = settings.interface_cell_size /
                                   double(1u << plate_levels) * (1 + 1e-9);
                target = level;
                for (double h = longest; h > fit; h /= 2)
                  ++target;
                for (double h = longest; 2 * h <= fit && target > 0; h *= 2)
                  --target;
                target = std::min(std::max(target, settings.min_level), cap);
              }
            if (in_band && level < target)
              {
                cell->set_refine_flag();
                changed = true;
              }
            else if (!in_band && level > settings.min_level)
              {
                cell->set_coarsen_flag();
                changed = true;
              }
            else if (level > target)
              {
                cell->set_coarsen_flag();
                changed = true;
              }
          }
      return Utilities::MPI::logical_or(changed, mpi_communicator);
    }

    template <int dim>
    void
    CahnHilliard<dim>::adapt_mesh()
    {
      // volume of a ghosted vector: reuse volume() through a temporary swap
      const auto volume_of = [this](const Vector &v) {
        const Vector saved = solution;
        solution           = v;
        const double V     = volume();
        solution           = saved;
        return V;
      };
      const double V_before = volume();
      // phi^n and phi^{n-1} too: the BDF2 step and its error estimate use
      // them after the remesh
      const double V_old_before   = volume_of(old_solution);
      const double V_older_before = volume_of(older_solution);
      if (!mark_cells())
        return;
      parallel::distributed::SolutionTransfer<dim, Vector> transfer(
        dof_handler);
      triangulation.prepare_coarsening_and_refinement();
      const std::vector<const Vector *> in = {&solution,
                                              &old_solution,
                                              &older_solution};
      transfer.prepare_for_coarsening_and_refinement(in);
      triangulation.execute_coarsening_and_refinement();
      setup_dofs();
      Vector new_u(locally_owned, mpi_communicator),
        new_old(locally_owned, mpi_communicator),
        new_older(locally_owned, mpi_communicator);
      std::vector<Vector *> out = {&new_u, &new_old, &new_older};
      transfer.interpolate(out);
      constraints.distribute(new_u);
      constraints.distribute(new_old);
      constraints.distribute(new_older);

      // Coarsening by interpolation is not conservative. Restore the volume
      // exactly with a correction localised at the interface:
      // phi += lambda g(phi), g = (phi-ca)(cb-phi)^+ (zero in the bulk).
      const auto restore = [&](Vector &owned, Vector &ghosted, const double V) {
        ghosted              = owned;
        const double V_after = volume_of(ghosted);
        if (V == V_after)
          return;
        const double ca = settings.energy->c_alpha(),
                     cb = settings.energy->c_beta();
        Vector                   g(locally_owned, mpi_communicator);
        const std::vector<bool> &is_phi = owned_dof_is_phi;
        for (unsigned int k = 0; k < is_phi.size(); ++k)
          if (is_phi[k])
            {
              const auto   i = locally_owned.nth_index_in_set(k);
              const double v = owned[i];
              g[i]           = std::max(0.0, (v - ca) * (cb - v));
            }
        g.compress(VectorOperation::insert);
        constraints.distribute(g);
        Vector g_ghosted(locally_owned, locally_relevant, mpi_communicator);
        g_ghosted       = g;
        const double Vg = volume_of(g_ghosted);
        if (Vg > 0)
          {
            owned.add((V - V_after) / Vg, g);
            ghosted = owned;
          }
      };
      restore(new_older, older_solution, V_older_before);
      restore(new_old, old_solution, V_old_before);
      restore(new_u, solution, V_before);
    }

    template <int dim>
    void
    CahnHilliard<dim>::stretch_gap(const double new_gap)
    {
      if (!(new_gap > 0))
        throw std::runtime_error("stretch_gap: the plate gap must be > 0");
      const double factor = new_gap / settings.plate_gap;
      // affine in z: hanging nodes, the cylinder manifold (axis z) and the
      // coarse mesh p4est refines from all stay consistent
      GridTools::transform(
        [factor](const Point<dim> &p) {
          Point<dim> q = p;
          q[dim - 1] *= factor;
          return q;
        },
        triangulation);
      settings.plate_gap = new_gap;
    }

    template <int dim>
    double
    CahnHilliard<dim>::min_cell_size() const
    {
      double h = std::numeric_limits<double>::max();
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          h = std::min(h, cell->minimum_vertex_distance());
      return Utilities::MPI::min(h, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::max_cell_edge() const
    {
      double h = 0;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          h = std::max(h, longest_edge(cell));
      return Utilities::MPI::max(h, mpi_communicator);
    }

    template <int dim>
    double
    CahnHilliard<dim>::geometric_factor() const
    {
      return settings.axisymmetric ? 2.0 * numbers::PI : 1.0;
    }

    template class CahnHilliard<2>;
    template class CahnHilliard<3>;
  } // namespace phase_field
} // namespace livebridge
