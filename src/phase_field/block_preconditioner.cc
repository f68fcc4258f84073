/**
 * Block preconditioner of the Cahn-Hilliard Newton systems (scalar AMG on
 * the mass and the two mass-plus-stiffness operators of the factorised Schur
 * complement); see the header.
 */
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <livebridge/phase_field/cahn_hilliard.h>

#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    template <int dim>
    BlockPreconditioner<dim>::BlockPreconditioner(
      const parallel::distributed::Triangulation<dim> &tria,
      const unsigned int                               degree,
      const bool                                       axisymmetric)
        : triangulation(tria)
        , axisymmetric(axisymmetric)
        , fe(degree)
        , quadrature(degree + 1)
        , scalar_dofs(tria)
    {
    }

    template <int dim>
    void
    BlockPreconditioner<dim>::setup(const DoFHandler<dim> &system)
    {
      system_dofs = &system;
      scalar_dofs.distribute_dofs(fe);
      owned = scalar_dofs.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(scalar_dofs, relevant);
      constraints.clear();
      constraints.reinit(relevant);
      DoFTools::make_hanging_node_constraints(scalar_dofs, constraints);
      constraints.close();

      const MPI_Comm                    comm = triangulation.get_communicator();
      TrilinosWrappers::SparsityPattern sp(owned, owned, relevant, comm);
      DoFTools::make_sparsity_pattern(scalar_dofs,
                                      sp,
                                      constraints,
                                      false,
                                      Utilities::MPI::this_mpi_process(comm));
      sp.compress();
      mass.reinit(sp);
      h_mobility.reinit(sp);
      h_gradient.reinit(sp);
      for (Vector *v : {&r1, &r2, &y1, &y2, &t1, &t2})
        v->reinit(owned, comm);
      const IndexSet &system_owned = system.locally_owned_dofs();
      system_work.reinit(system_owned, comm);
      system_product.reinit(system_owned, comm);

      // the DoFs of both components at a support point belong to the rank
      // that owns the scalar DoF there (same geometric object)
      const auto                          &system_fe = system.get_fe();
      std::vector<types::global_dof_index> system_indices(
        system_fe.n_dofs_per_cell()),
        scalar_indices(fe.n_dofs_per_cell());
      std::vector<bool> seen(system_owned.n_elements(), false);
      map[0].clear();
      map[1].clear();
      for (const auto &cell : system.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(system_indices);
            const typename DoFHandler<dim>::active_cell_iterator scalar_cell(
              &triangulation, cell->level(), cell->index(), &scalar_dofs);
            scalar_cell->get_dof_indices(scalar_indices);
            for (unsigned int k = 0; k < system_indices.size(); ++k)
              {
                if (!system_owned.is_element(system_indices[k]))
                  continue;
                const unsigned int p =
                  system_owned.index_within_set(system_indices[k]);
                if (seen[p])
                  continue;
                seen[p]              = true;
                const auto [c, base] = system_fe.system_to_component_index(k);
                const types::global_dof_index s = scalar_indices[base];
                if (!owned.is_element(s))
                  throw std::logic_error(
                    "block preconditioner: a system DoF and its scalar DoF "
                    "are owned by different ranks");
                map[c].emplace_back(p, owned.index_within_set(s));
              }
          }
    }

    template <int dim>
    void
    BlockPreconditioner<dim>::update(const Coefficients &k,
                                     const Vector       &old_solution)
    {
      a0 = k.a0;
      // a c = 1/a0 and a M_ref = c kappa balance the two factors of S~
      const double m_ref = k.mobility.constant + k.mobility.tissue;
      const double kappa = k.energy->gradient_coefficient();
      const double a     = std::sqrt(kappa / (a0 * m_ref));
      const double c     = 1.0 / (a0 * a);

      mass                            = 0;
      h_mobility                      = 0;
      h_gradient                      = 0;
      const auto           &system_fe = system_dofs->get_fe();
      FEValues<dim>         fv_system(system_fe, quadrature, update_values);
      FEValues<dim>         fv(fe,
                       quadrature,
                       update_values | update_gradients |
                         update_quadrature_points | update_JxW_values);
      const QGauss<dim - 1> face_quadrature(fe.degree + 1);
      FEFaceValues<dim>     fv_face_system(system_fe,
                                       face_quadrature,
                                       update_values);
      FEFaceValues<dim>     fv_face(fe,
                                face_quadrature,
                                update_values | update_quadrature_points |
                                  update_JxW_values);
      std::vector<double>   face_phi_old(face_quadrature.size());
      const unsigned int    n  = fe.n_dofs_per_cell();
      const unsigned int    nq = quadrature.size();
      FullMatrix<double>    cell_mass(n, n), cell_mobility(n, n),
        cell_gradient(n, n);
      std::vector<double>                  phi_old(nq);
      std::vector<types::global_dof_index> indices(n);
      const FEValuesExtractors::Scalar     phi_x(0);
      for (const auto &cell : system_dofs->active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const typename DoFHandler<dim>::active_cell_iterator scalar_cell(
              &triangulation, cell->level(), cell->index(), &scalar_dofs);
            fv_system.reinit(cell);
            fv.reinit(scalar_cell);
            fv_system[phi_x].get_function_values(old_solution, phi_old);
            cell_mass     = 0;
            cell_mobility = 0;
            cell_gradient = 0;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const double w =
                  (axisymmetric ? fv.quadrature_point(q)[0] : 1.0) * fv.JxW(q);
                const double mobility =
                  k.mobility.at_fraction(k.energy->tissue_fraction(phi_old[q]));
                const double curvature =
                  k.bulk_curvature ? std::max(0.0, k.bulk_curvature(phi_old[q]))
                                   : 0.0;
                for (unsigned int i = 0; i < n; ++i)
                  for (unsigned int j = 0; j < n; ++j)
                    {
                      const double m =
                        fv.shape_value(i, q) * fv.shape_value(j, q) * w;
                      const double g =
                        fv.shape_grad(i, q) * fv.shape_grad(j, q) * w;
                      cell_mass(i, j) += m;
                      cell_mobility(i, j) += m + a * mobility * g;
                      cell_gradient(i, j) +=
                        m + c * (kappa * g + curvature * m);
                    }
              }
            if (k.wall_curvature)
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    (cell->face(f)->boundary_id() == boundary::bottom_plate ||
                     cell->face(f)->boundary_id() == boundary::top_plate))
                  {
                    fv_face_system.reinit(cell, f);
                    fv_face.reinit(scalar_cell, f);
                    fv_face_system[phi_x].get_function_values(old_solution,
                                                              face_phi_old);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        const double w =
                          (axisymmetric ? fv_face.quadrature_point(q)[0]
                                        : 1.0) *
                          fv_face.JxW(q) * c *
                          std::max(0.0, k.wall_curvature(face_phi_old[q]));
                        for (unsigned int i = 0; i < n; ++i)
                          for (unsigned int j = 0; j < n; ++j)
                            cell_gradient(i, j) += fv_face.shape_value(i, q) *
                                                   fv_face.shape_value(j, q) *
                                                   w;
                      }
                  }
            scalar_cell->get_dof_indices(indices);
            constraints.distribute_local_to_global(cell_mass, indices, mass);
            constraints.distribute_local_to_global(cell_mobility,
                                                   indices,
                                                   h_mobility);
            constraints.distribute_local_to_global(cell_gradient,
                                                   indices,
                                                   h_gradient);
          }
      mass.compress(VectorOperation::add);
      h_mobility.compress(VectorOperation::add);
      h_gradient.compress(VectorOperation::add);

      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic              = true;
      data.higher_order_elements = fe.degree > 1;
      data.smoother_sweeps       = 2;
      data.aggregation_threshold = 0.02;
      jacobi_mass.initialize(mass);
      amg_mobility.initialize(h_mobility, data);
      amg_gradient.initialize(h_gradient, data);
    }

    template <int dim>
    void
    BlockPreconditioner<dim>::extract(const Vector      &system,
                                      const unsigned int c,
                                      Vector            &scalar) const
    {
      const double *from = system.begin();
      double       *to   = scalar.begin();
      for (const auto &[p, s] : map[c])
        to[s] = from[p];
    }

    template <int dim>
    void
    BlockPreconditioner<dim>::insert(const Vector      &scalar,
                                     const unsigned int c,
                                     Vector            &system) const
    {
      const double *from = scalar.begin();
      double       *to   = system.begin();
      for (const auto &[p, s] : map[c])
        to[p] = from[s];
    }

    template <int dim>
    void
    BlockPreconditioner<dim>::vmult(Vector &dst, const Vector &src) const
    {
      if (jacobian == nullptr)
        throw std::logic_error("block preconditioner: no Jacobian set");
      extract(src, 0, r1);
      extract(src, 1, r2);
      // x = A^{-1} b by CG to the relative inner_tolerance (a stalled CG
      // still hands back its best x: FGMRES only needs an approximation)
      const auto inverse = [this](const TrilinosWrappers::SparseMatrix &A,
                                  const auto                           &P,
                                  Vector                               &x,
                                  const Vector                         &b) {
        SolverControl    control(100, inner_tolerance * b.l2_norm());
        SolverCG<Vector> cg(control);
        x = 0;
        try
          {
            cg.solve(A, x, b, P);
          }
        catch (const SolverControl::NoConvergence &)
          {
          }
        inner_iterations += control.last_step();
        ++inner_solves;
      };
      // y1 = (a0 M)^{-1} r1
      inverse(mass, jacobi_mass, y1, r1);
      y1 /= a0;
      // r2 - J21 y1, J21 taken from the Newton matrix itself
      system_work = 0;
      insert(y1, 0, system_work);
      jacobian->vmult(system_product, system_work);
      extract(system_product, 1, t2);
      r2 -= t2;
      // y2 = S~^{-1} (r2 - J21 y1) = (M + a K_M)^{-1} M (M + c kappa K)^{-1}
      inverse(h_gradient, amg_gradient, t1, r2);
      mass.vmult(t2, t1);
      inverse(h_mobility, amg_mobility, y2, t2);
      dst = 0;
      insert(y1, 0, dst);
      insert(y2, 1, dst);
    }

    template class BlockPreconditioner<2>;
    template class BlockPreconditioner<3>;
  } // namespace phase_field
} // namespace livebridge
