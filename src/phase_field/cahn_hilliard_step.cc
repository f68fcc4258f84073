/**
 * Cahn-Hilliard core, part 2: the convex-splitting time step (Newton on the
 * mixed (phi, mu) system) and its linear solver.
 */
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_solver.h>

#include <livebridge/phase_field/cahn_hilliard.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>
#include <Teuchos_ParameterList.hpp>

#include <boost/signals2.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    namespace
    {
      /**
       * The curvatures of f and f_w in phi^{n+1} as a step treats them (the
       * Jacobian's and the block preconditioner's coefficients), and the
       * stabilisers S of the wetting and the bulk term (convex splitting:
       * f_w + S psi^2/2 implicit, -S psi^2/2 explicit; linearised:
       * f'(phi^n) + S_bulk (phi^{n+1} - phi^n), likewise f_w').
       */
      struct TreatedCurvature
      {
        TreatedCurvature(const FreeEnergy     &energy,
                         const EnergyTreatment treatment,
                         const double          friction)
            : energy(energy)
            , treatment(treatment)
            , wall_stabiliser(treatment == EnergyTreatment::convex_splitting
                                ? energy.wall_stabiliser()
                              : treatment == EnergyTreatment::linearised
                                ? energy.linear_wall_stabiliser()
                                : 0.0)
            , bulk_stabiliser(treatment == EnergyTreatment::linearised
                                ? energy.bulk_stabiliser()
                                : 0.0)
            , friction(friction)
        {
        }
        double
        bulk(const double phi) const
        {
          return treatment == EnergyTreatment::convex_splitting
                   ? energy.convex_second(phi)
                 : treatment == EnergyTreatment::linearised
                   ? bulk_stabiliser
                   : energy.bulk_second(phi);
        }
        double
        wall(const double phi) const
        {
          return (treatment == EnergyTreatment::linearised
                    ? 0.0
                    : energy.wall_second(phi)) +
                 wall_stabiliser + friction;
        }
        const FreeEnergy     &energy;
        const EnergyTreatment treatment;
        const double          wall_stabiliser, bulk_stabiliser, friction;
      };
    } // namespace

    template <int dim>
    void
    CahnHilliard<dim>::update_far_medium()
    {
      choose_far_medium_cells();
    }

    template <int dim>
    void
    CahnHilliard<dim>::choose_far_medium_cells() const
    {
      far_medium_cells.clear();
      if (!settings.far_medium_energy)
        return;
      // far: every phi coefficient of the cell and of its face neighbours
      // (the finer ones across a hanging face) within the band threshold of
      // the medium, so that the interface's foot, and the cells it moves
      // into before the next update, keep the regular wells
      const FreeEnergy &near      = *settings.energy;
      const double      tolerance = near.band_threshold() * near.phase_scale();
      std::vector<double> values(fe.n_dofs_per_cell());
      const auto          in_medium = [&](const auto &c) {
        c->get_dof_values(solution, values.begin(), values.end());
        for (unsigned int k = 0; k < values.size(); ++k)
          if (fe.system_to_component_index(k).first == 0 &&
              std::abs(values[k] - near.c_alpha()) > tolerance)
            return false;
        return true;
      };
      far_medium_cells.assign(triangulation.n_active_cells(), 0);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() && in_medium(cell))
          {
            bool far = true;
            for (const auto f : cell->face_indices())
              {
                if (!far || cell->at_boundary(f))
                  continue;
                const auto neighbor = cell->neighbor(f);
                if (neighbor->has_children())
                  {
                    for (unsigned int sf = 0; sf < cell->face(f)->n_children();
                         ++sf)
                      far = far &&
                            in_medium(cell->neighbor_child_on_subface(f, sf));
                  }
                else
                  far = in_medium(neighbor);
              }
            far_medium_cells[cell->active_cell_index()] = far;
          }
    }

    template <int dim>
    const FreeEnergy &
    CahnHilliard<dim>::energy_on(
      const typename DoFHandler<dim>::active_cell_iterator &cell) const
    {
      if (!settings.far_medium_energy)
        return *settings.energy;
      if (far_medium_cells.empty())
        choose_far_medium_cells();
      return far_medium_cells[cell->active_cell_index()]
               ? *settings.far_medium_energy
               : *settings.energy;
    }

    template <int dim>
    void
    CahnHilliard<dim>::assemble_newton_system(const double dt,
                                              const bool   with_matrix)
    {
      if (with_matrix)
        {
          system_matrix = 0;
          if (direct_solver_cache)
            direct_solver_cache->current = false;
        }
      system_rhs              = 0;
      const FreeEnergy &e     = *settings.energy;
      const Mobility   &M_of  = settings.mobility;
      const double      kappa = e.gradient_coefficient();
      const bool split = energy_treatment == EnergyTreatment::convex_splitting;
      const bool linearised  = energy_treatment == EnergyTreatment::linearised;
      const bool lagged_flux = explicit_flux;
      const TreatedCurvature curvature(
        e,
        energy_treatment,
        settings.contact_line_mobility > 0
          ? 1.0 / (settings.contact_line_mobility * dt)
          : 0.0);
      const double S        = curvature.wall_stabiliser;
      const double S_bulk   = curvature.bulk_stabiliser;
      const double friction = curvature.friction;
      // the far medium's bulk curvature (energy_on()); its plate energy and
      // stabilisers are those of e
      const std::unique_ptr<const TreatedCurvature> far_curvature =
        settings.far_medium_energy
          ? std::make_unique<const TreatedCurvature>(
              *settings.far_medium_energy, energy_treatment, friction)
          : nullptr;

      const QGauss<dim - 1>                face_quadrature(fe.degree + 2);
      FEValues<dim>                        fe_values(fe,
                              quadrature,
                              update_values | update_gradients |
                                update_quadrature_points | update_JxW_values);
      FEFaceValues<dim>                    fe_face(fe,
                                face_quadrature,
                                update_values | update_quadrature_points |
                                  update_JxW_values);
      const FEValuesExtractors::Scalar     phi_x(0), mu_x(1);
      const unsigned int                   n  = fe.n_dofs_per_cell();
      const unsigned int                   nq = quadrature.size();
      FullMatrix<double>                   cell_matrix(n, n);
      dealii::Vector<double>               cell_rhs(n);
      std::vector<types::global_dof_index> dofs(n);
      std::vector<double> phi(nq), phi_old(nq), phi_older(nq), mu(nq);
      // d phi/dt = a0 phi^{n+1} + a1 phi^n + a2 phi^{n-1} (the scheme's)
      const double                a0           = time_derivative.a0;
      const double                a1           = time_derivative.a1;
      const double                a2           = time_derivative.a2;
      const bool                  three_levels = a2 != 0;
      std::vector<Tensor<1, dim>> grad_phi(nq), grad_mu(nq), grad_mu_old(nq);
      std::vector<double>         sv(n), sc(n);
      std::vector<Tensor<1, dim>> sgv(n), sgc(n);
      std::vector<unsigned int>   component(n);
      std::vector<unsigned int>   phi_shapes, mu_shapes;
      for (unsigned int k = 0; k < n; ++k)
        {
          component[k] = fe.system_to_component_index(k).first;
          (component[k] == 0 ? phi_shapes : mu_shapes).push_back(k);
        }
      std::vector<double> fphi(face_quadrature.size()),
        fphi_old(face_quadrature.size());
      // the cell's coefficients of each state, read once per cell (the
      // FEValues views then evaluate them without another global lookup)
      std::vector<double> local(n), local_old(n), local_older(n);

      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell_matrix = 0;
            cell_rhs    = 0;
            fe_values.reinit(cell);
            // the bulk energy of this cell (fixed between far-medium updates)
            const FreeEnergy       &e_cell = energy_on(cell);
            const TreatedCurvature &curvature_cell =
              &e_cell == &e ? curvature : *far_curvature;
            cell->get_dof_values(solution, local.begin(), local.end());
            cell->get_dof_values(old_solution,
                                 local_old.begin(),
                                 local_old.end());
            const auto &phi_view = fe_values[phi_x];
            const auto &mu_view  = fe_values[mu_x];
            phi_view.get_function_values_from_local_dof_values(local, phi);
            phi_view.get_function_values_from_local_dof_values(local_old,
                                                               phi_old);
            if (three_levels)
              {
                cell->get_dof_values(older_solution,
                                     local_older.begin(),
                                     local_older.end());
                phi_view.get_function_values_from_local_dof_values(local_older,
                                                                   phi_older);
              }
            phi_view.get_function_gradients_from_local_dof_values(local,
                                                                  grad_phi);
            mu_view.get_function_values_from_local_dof_values(local, mu);
            mu_view.get_function_gradients_from_local_dof_values(local,
                                                                 grad_mu);
            if (lagged_flux)
              mu_view.get_function_gradients_from_local_dof_values(local_old,
                                                                   grad_mu_old);
            const std::size_t first = cell->active_cell_index() * nq;
            for (unsigned int q = 0; q < nq; ++q)
              {
                const Point<dim> &x     = fe_values.quadrature_point(q);
                const double      w     = weight(x) * fe_values.JxW(q);
                const double      g_phi = source_phi ? source_phi(x) : 0.0;
                const double      g_mu  = source_mu ? source_mu(x) : 0.0;
                const double      rate  = a0 * phi[q] +
                                    a1 * transport.old_mass_scale * phi_old[q] +
                                    (three_levels ? a2 * phi_older[q] : 0.0);
                // transport: explicit source, advection of phi^{n+1}
                const double source =
                  transport.source.empty() ? 0.0 : transport.source[first + q];
                const Tensor<1, dim> v = transport.velocity.empty()
                                           ? Tensor<1, dim>()
                                           : transport.velocity[first + q];
                // f' at phi^{n+1}; split: convex part at phi^{n+1}, concave
                // part at phi^n; linearised: f'(phi^n) + S (phi - phi^n)
                const double fprime =
                  split ? e_cell.convex_derivative(phi[q]) +
                            e_cell.concave_derivative(phi_old[q])
                  : linearised ? e_cell.bulk_derivative(phi_old[q]) +
                                   S_bulk * (phi[q] - phi_old[q])
                               : e_cell.bulk_derivative(phi[q]);
                const double f2 = curvature_cell.bulk(phi[q]);
                // mobility lagged in phi (linear in mu^{n+1}, energy stable)
                // (the DAE of an external integrator: at phi^{n+1})
                const double M = M_of.at_fraction(
                  e.tissue_fraction(dae_mode ? phi[q] : phi_old[q]));
                // explicit Euler: flux and advection at t_n
                const Tensor<1, dim> flux =
                  M * (lagged_flux ? grad_mu_old[q] : grad_mu[q]);
                const double advected = lagged_flux ? phi_old[q] : phi[q];
                // shape values and gradients at q, evaluated once; FE_Q x
                // FE_Q is primitive, so shape k is nonzero only in its own
                // component and sv/sgv (phi) or sc/sgc (mu) is zero
                for (unsigned int k = 0; k < n; ++k)
                  {
                    const double          value  = fe_values.shape_value(k, q);
                    const Tensor<1, dim> &grad   = fe_values.shape_grad(k, q);
                    const bool            is_phi = component[k] == 0;
                    sv[k]                        = is_phi ? value : 0.0;
                    sgv[k] = is_phi ? grad : Tensor<1, dim>();
                    sc[k]  = is_phi ? 0.0 : value;
                    sgc[k] = is_phi ? Tensor<1, dim>() : grad;
                  }
                for (unsigned int i = 0; i < n; ++i)
                  {
                    const double          vi  = sv[i];
                    const Tensor<1, dim> &gvi = sgv[i];
                    const double          ci  = sc[i];
                    const Tensor<1, dim> &gci = sgc[i];
                    // residual (phi equation tested with vi, mu equation with
                    // ci)
                    cell_rhs(i) -= ((rate - g_phi - source) * vi +
                                    (flux - advected * v) * gvi +
                                    (mu[q] - fprime - g_mu) * ci -
                                    kappa * grad_phi[q] * gci) *
                                   w;
                    // phi rows: (a0 vj vi - vj v.gvi) + M gcj.gvi;
                    // mu rows: cj ci - f2 vj ci - kappa gvj.gci; each sum
                    // runs over the shapes of the component it involves
                    if (!with_matrix)
                      continue;
                    if (component[i] == 0)
                      {
                        const double phi_coefficient =
                          (a0 * vi - (lagged_flux ? 0.0 : v * gvi)) * w;
                        const Tensor<1, dim> mu_coefficient =
                          (lagged_flux ? 0.0 : M * w) * gvi;
                        for (const unsigned int j : phi_shapes)
                          cell_matrix(i, j) += sv[j] * phi_coefficient;
                        for (const unsigned int j : mu_shapes)
                          cell_matrix(i, j) += sgc[j] * mu_coefficient;
                      }
                    else
                      {
                        const double         mu_coefficient  = ci * w;
                        const double         phi_coefficient = -f2 * ci * w;
                        const Tensor<1, dim> grad_coefficient =
                          (-kappa * w) * gci;
                        for (const unsigned int j : mu_shapes)
                          cell_matrix(i, j) += sc[j] * mu_coefficient;
                        for (const unsigned int j : phi_shapes)
                          cell_matrix(i, j) +=
                            sv[j] * phi_coefficient + sgv[j] * grad_coefficient;
                      }
                  }
              }
            if (e.has_wall_energy() || friction > 0)
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary() &&
                    (cell->face(f)->boundary_id() == boundary::bottom_plate ||
                     cell->face(f)->boundary_id() == boundary::top_plate))
                  {
                    fe_face.reinit(cell, f);
                    fe_face[phi_x].get_function_values_from_local_dof_values(
                      local, fphi);
                    fe_face[phi_x].get_function_values_from_local_dof_values(
                      local_old, fphi_old);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        const double w =
                          weight(fe_face.quadrature_point(q)) * fe_face.JxW(q);
                        const double r_wall =
                          e.wall_derivative(linearised ? fphi_old[q]
                                                       : fphi[q]) +
                          (S + friction) * (fphi[q] - fphi_old[q]);
                        const double d_wall = curvature.wall(fphi[q]);
                        for (unsigned int i = 0; i < n; ++i)
                          {
                            const double ci = fe_face[mu_x].value(i, q);
                            if (ci == 0)
                              continue;
                            cell_rhs(i) += r_wall * ci * w;
                            if (with_matrix)
                              for (unsigned int j = 0; j < n; ++j)
                                cell_matrix(i, j) -=
                                  d_wall * fe_face[phi_x].value(j, q) * ci * w;
                          }
                      }
                  }
            cell->get_dof_indices(dofs);
            if (with_matrix)
              constraints.distribute_local_to_global(
                cell_matrix, cell_rhs, dofs, system_matrix, system_rhs);
            else
              constraints.distribute_local_to_global(cell_rhs,
                                                     dofs,
                                                     system_rhs);
          }
      if (with_matrix)
        system_matrix.compress(VectorOperation::add);
      system_rhs.compress(VectorOperation::add);
    }

    /**
     * Amesos solver kept alive between solves: the symbolic factorisation
     * (ordering) is done once per mesh, every Newton iteration only
     * refactorises numerically. Any change of the triangulation (refinement,
     * coarsening, repartitioning) invalidates it through the
     * triangulation's any_change signal.
     */
    template <int dim>
    struct CahnHilliard<dim>::DirectSolverCache
    {
      Epetra_LinearProblem               problem;
      std::unique_ptr<Amesos_BaseSolver> solver;
      const Epetra_CrsMatrix            *matrix = nullptr;
      bool                               valid  = false;
      /** Factors exist (of some earlier Jacobian on this mesh). */
      bool factored = false;
      /** The last GMRES solve was slow: refactorise at the next solve. */
      bool refactor = false;
      /** The factors are of system_matrix as it is now: one direct solve. */
      bool                               current = false;
      boost::signals2::scoped_connection connection;

      /** Apply the stored LU factors: dst = LU^{-1} src. */
      void
      vmult(Vector &dst, const Vector &src) const
      {
        auto &p = const_cast<Epetra_LinearProblem &>(problem);
        p.SetLHS(&dst.trilinos_vector());
        p.SetRHS(const_cast<Epetra_MultiVector *>(
          static_cast<const Epetra_MultiVector *>(&src.trilinos_vector())));
        const int status = solver->Solve();
        // dst and src live only as long as this call (GMRES' work vectors,
        // system_rhs until the next mesh change). Amesos_Klu's
        // SymbolicFactorization on more than one rank reads
        // GetRHS()->NumVectors() to size its serial vectors: a dangling RHS
        // gives it a garbage count (gigabytes, or a throw on one rank only
        // and ranks that no longer agree on the step).
        p.SetLHS(nullptr);
        p.SetRHS(nullptr);
        if (status != 0)
          throw std::runtime_error("Amesos solve failed");
      }
    };

    template <int dim>
    unsigned int
    CahnHilliard<dim>::solve_linear_iterative(Vector &update)
    {
      block_preconditioner->set_jacobian(system_matrix);
      // Inexact Newton: aim at a relative reduction of 1e-8, accept 1e-4
      // (the forcing term of Eisenstat and Walker's choice 1) when GMRES
      // stalls, which happens near equilibrium when the Jacobian has the
      // near-null modes of a neutral interface shift. The Newton test is on
      // the size of the update, so a 1e-4 accurate update changes only how
      // fast Newton converges, not the converged state.
      const double         r0 = system_rhs.l2_norm();
      SolverControl        control(linear_max_iterations, 1e-8 * r0);
      SolverFGMRES<Vector> gmres(control,
                                 SolverFGMRES<Vector>::AdditionalData(100));
      update = 0;
      try
        {
          gmres.solve(system_matrix, update, system_rhs, *block_preconditioner);
        }
      catch (const SolverControl::NoConvergence &)
        {
          if (!(control.last_value() <= 1e-4 * r0))
            throw std::runtime_error(
              "GMRES (AMG block preconditioner) reduced the residual only "
              "by " +
              std::to_string(control.last_value() / r0) + " in " +
              std::to_string(control.last_step()) + " iterations");
        }
      constraints.distribute(update);
      return std::max(1u, control.last_step());
    }

    template <int dim>
    void
    CahnHilliard<dim>::forget_solver_state()
    {
      if (direct_solver_cache)
        {
          direct_solver_cache->solver.reset();
          direct_solver_cache->valid    = false;
          direct_solver_cache->factored = false;
          direct_solver_cache->refactor = false;
        }
      if (block_preconditioner)
        block_preconditioner->setup(dof_handler);
    }

    template <int dim>
    void
    CahnHilliard<dim>::request_refactorisation()
    {
      if (direct_solver_cache)
        direct_solver_cache->refactor = true;
    }

    template <int dim>
    bool
    CahnHilliard<dim>::solve_with_stored_factors(Vector &update)
    {
      if (block_preconditioner || !direct_solver_cache)
        return false;
      DirectSolverCache &cache = *direct_solver_cache;
      if (!cache.valid || !cache.factored ||
          cache.matrix != &system_matrix.trilinos_matrix())
        return false;
      update = 0;
      cache.vmult(update, system_rhs);
      constraints.distribute(update);
      return true;
    }

    template <int dim>
    unsigned int
    CahnHilliard<dim>::solve_linear(Vector &update)
    {
      if (block_preconditioner)
        return solve_linear_iterative(update);
      if (!direct_solver_cache)
        {
          direct_solver_cache      = std::make_shared<DirectSolverCache>();
          DirectSolverCache *cache = direct_solver_cache.get();
          // Free the solver while the matrix it was built on still exists:
          // setup_dofs() reinitialises system_matrix after the mesh change,
          // and Amesos_Mumps' destructor reads the old matrix (it crashed in
          // Amesos_Mumps::Destroy() after the first coarsening otherwise).
          cache->connection =
            triangulation.signals.any_change.connect([cache]() {
              cache->solver.reset();
              cache->valid    = false;
              cache->factored = false;
              cache->current  = false;
            });
        }
      DirectSolverCache      &cache = *direct_solver_cache;
      const Epetra_CrsMatrix &A     = system_matrix.trilinos_matrix();
      if (!cache.valid || cache.matrix != &A)
        {
          cache.solver.reset();
          cache.factored = false;
          cache.problem.SetOperator(const_cast<Epetra_CrsMatrix *>(&A));
          Amesos      factory;
          const char *name =
            settings.linear_solver == "mumps" ? "Amesos_Mumps" : "Amesos_Klu";
          cache.solver.reset(factory.Create(name, cache.problem));
          if (!cache.solver)
            throw std::runtime_error(std::string("Amesos solver ") + name +
                                     " is not available");
          if (settings.linear_solver == "mumps")
            {
              // no row/column scaling (ICNTL(8) = 0): the Newton matrices
              // are assembled in consistent units, and MUMPS's automatic
              // scaling took 15-20 % of every factorisation (docs/numerics.md)
              Teuchos::ParameterList list;
              list.sublist("mumps").set("ICNTL(8)", 0);
              if (cache.solver->SetParameters(list) != 0)
                throw std::runtime_error(
                  "Amesos MUMPS rejected its parameters");
            }
          if (cache.solver->SymbolicFactorization() != 0)
            throw std::runtime_error("Amesos symbolic factorisation failed");
          cache.matrix = &A;
          cache.valid  = true;
        }
      if (cache.factored && cache.current)
        {
          update = 0;
          cache.vmult(update, system_rhs);
          constraints.distribute(update);
          return 1;
        }
      unsigned int iterations = 0;
      if (settings.reuse_factorisation && cache.factored && !cache.refactor)
        {
          // GMRES on the current Jacobian, preconditioned by the factors of
          // an earlier one (same mesh, nearby state and dt)
          const unsigned int  max_iterations = 30;
          ReductionControl    control(max_iterations, 1e-300, 1e-10);
          SolverGMRES<Vector> gmres(
            control, SolverGMRES<Vector>::AdditionalData(max_iterations + 2));
          try
            {
              update = 0;
              gmres.solve(system_matrix, update, system_rhs, cache);
              iterations     = control.last_step();
              cache.refactor = iterations > 8;
              constraints.distribute(update);
              return std::max(1u, iterations);
            }
          catch (const SolverControl::NoConvergence &)
            {
              iterations = control.last_step();
            }
        }
      if (cache.solver->NumericFactorization() != 0)
        {
          cache.valid    = false;
          cache.factored = false;
          throw std::runtime_error("Amesos numeric factorisation failed");
        }
      cache.factored = true;
      cache.refactor = false;
      cache.current  = true;
      update         = 0;
      cache.vmult(update, system_rhs);
      constraints.distribute(update);
      return iterations + 1;
    }

    template <int dim>
    void
    CahnHilliard<dim>::update_block_preconditioner(const double dt)
    {
      if (!block_preconditioner)
        return;
      typename BlockPreconditioner<dim>::Coefficients k;
      const double friction = settings.contact_line_mobility > 0
                                ? 1.0 / (settings.contact_line_mobility * dt)
                                : 0.0;
      const auto   curvature =
        std::make_shared<const TreatedCurvature>(*settings.energy,
                                                 energy_treatment,
                                                 friction);
      k.a0             = time_derivative.a0;
      k.mobility       = settings.mobility;
      k.energy         = settings.energy;
      k.bulk_curvature = [curvature](const double phi) {
        return curvature->bulk(phi);
      };
      if (settings.energy->has_wall_energy() || friction > 0)
        k.wall_curvature = [curvature](const double phi) {
          return curvature->wall(phi);
        };
      block_preconditioner->update(k, old_solution);
    }

    template <int dim>
    StepInfo
    CahnHilliard<dim>::step(const double dt)
    {
      return step(dt, *create_time_scheme(settings.scheme));
    }

    template <int dim>
    StepInfo
    CahnHilliard<dim>::step(const double dt, const TimeScheme &scheme)
    {
      oldest_solution  = older_solution;
      older_solution   = old_solution;
      old_solution     = solution;
      time_derivative  = scheme.time_derivative(dt);
      energy_treatment = scheme.energy_treatment();
      explicit_flux    = scheme.explicit_flux();
      StepInfo info;
      Vector   u(locally_owned, mpi_communicator),
        du(locally_owned, mpi_communicator);
      u                     = solution;
      const Extrapolation e = scheme.predictor(dt);
      if (e.order == 2 && has_older)
        {
          // quadratic predictor through phi^n, phi^{n-1}, phi^{n-2}
          const double d1 = e.dt1, d2 = e.dt2;
          Vector       older_owned(locally_owned, mpi_communicator);
          u *= (dt + d1) * (dt + d1 + d2) / (d1 * (d1 + d2));
          older_owned = older_solution;
          u.add(-dt * (dt + d1 + d2) / (d1 * d2), older_owned);
          older_owned = oldest_solution;
          u.add(dt * (dt + d1) / ((d1 + d2) * d2), older_owned);
          solution = u;
        }
      else if (e.order == 1 && has_older)
        {
          // predictor: u = phi^n + dt/dt_old (phi^n - phi^{n-1})
          Vector older_owned(locally_owned, mpi_communicator);
          older_owned = older_solution;
          du          = old_solution;
          du.add(-1.0, older_owned);
          u.add(dt / e.dt1, du);
          solution = u;
        }
      update_block_preconditioner(dt);
      const double scale = settings.energy->phase_scale();
      // owned DoFs of phi, for the update norm
      const std::vector<bool> &is_phi         = owned_dof_is_phi;
      const auto               max_phi_update = [&](const Vector &update) {
        // update is not ghosted: its k-th local entry is the k-th owned DoF
        const double *local = update.trilinos_vector()[0];
        double        m     = 0;
        for (unsigned int k = 0; k < is_phi.size(); ++k)
          if (is_phi[k])
            m = std::max(m, std::abs(local[k]));
        return Utilities::MPI::max(m, mpi_communicator);
      };
      double last_du = 0;
      for (unsigned int it = 0; it < settings.max_newton; ++it)
        {
          Timer timer;
          assemble_newton_system(dt);
          info.assembly_seconds += timer.wall_time();
          info.residual = system_rhs.l2_norm();
          du            = 0;
          timer.restart();
          // Simplified-Newton acceptance: once Newton is in its local regime
          // (last update below 1 % of the wells' distance), the update with
          // the factors in place costs a triangular solve. If that update
          // already meets the tolerance, the step has converged without a
          // new factorisation. With the piecewise quadratic obstacle
          // energies a Newton step is exact once the active set has settled,
          // so this test accepts at round-off.
          if (settings.simplified_newton_test && it > 0 &&
              last_du < 1e-2 * scale && solve_with_stored_factors(du))
            {
              info.solve_seconds += timer.wall_time();
              ++info.linear_iterations;
              const double max_du = max_phi_update(du);
              if (max_du <= settings.newton_tolerance * scale)
                {
                  u.add(1.0, du);
                  solution = u;
                  ++info.newton_iterations;
                  ++info.simplified_updates;
                  info.converged = true;
                  break;
                }
              du = 0;
              timer.restart();
            }
          try
            {
              info.linear_iterations += solve_linear(du);
            }
          catch (const std::exception &e)
            {
              info.solve_seconds += timer.wall_time();
              info.failure = std::string("linear solver: ") + e.what();
              break;
            }
          info.solve_seconds += timer.wall_time();
          u.add(1.0, du);
          solution = u;
          ++info.newton_iterations;
          const double max_du = max_phi_update(du);
          last_du             = max_du;
          if (!std::isfinite(max_du) || max_du > 10 * scale)
            {
              info.failure = "Newton diverged (update of phi " +
                             std::to_string(max_du / scale) +
                             " times the wells' distance)";
              break;
            }
          if (max_du <= settings.newton_tolerance * scale || scheme.is_linear())
            {
              info.converged = true;
              break;
            }
        }
      if (!info.converged && info.failure.empty())
        info.failure = "Newton not converged in " +
                       std::to_string(settings.max_newton) +
                       " iterations (last update of phi " +
                       std::to_string(last_du / scale) + ")";
      if (!info.converged)
        reject_step();
      else
        has_older = true;
      return info;
    }

    template <int dim>
    void
    CahnHilliard<dim>::reject_step()
    {
      solution       = old_solution;
      old_solution   = older_solution;
      older_solution = oldest_solution;
    }

    template class CahnHilliard<2>;
    template class CahnHilliard<3>;
  } // namespace phase_field
} // namespace livebridge
