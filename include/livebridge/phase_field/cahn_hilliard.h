#pragma once

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/numerics/data_out.h>

#include <livebridge/phase_field/block_preconditioner.h>
#include <livebridge/phase_field/free_energy.h>
#include <livebridge/phase_field/time_scheme.h>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    /** Boundary ids of the phase-field domain (also the gmsh physical tags). */
    namespace boundary
    {
      constexpr dealii::types::boundary_id bottom_plate = 1;
      constexpr dealii::types::boundary_id top_plate    = 2;
      constexpr dealii::types::boundary_id outer_wall   = 3;
      constexpr dealii::types::boundary_id axis         = 4;
    } // namespace boundary

    /**
     * Everything the Cahn-Hilliard core needs, in the code's units (µm, h,
     * mN/m), already derived from the scene (make_settings): geometry, mesh,
     * free energy, mobility, time scheme and solvers.
     */
    struct CahnHilliardSettings
    {
      // geometry
      bool         axisymmetric  = true; ///< dim = 2: (r,z) with r-weights
      double       plate_gap     = 1.0;  ///< b: plates at z = -b/2, +b/2
      double       domain_radius = 1.0;  ///< R: truncation radius
      std::string  mesh_file;            ///< empty: GridGenerator
      unsigned int coarse_cells_across_gap = 1;
      /** 3D GridGenerator cylinder: false: GridGenerator::subdivided_cylinder
       *  (five coarse cells per layer, flat); true: a refined disk extruded
       *  in layers (about cubic coarse cells). */
      bool         cubic_cylinder_cells = false;
      unsigned int min_level = 2, max_level = 4;
      double       refinement_threshold = 1e-3;
      /** Interface cells within plate_refinement_distance of a plate are
       *  refined to max_level + plate_refinement_levels (contact lines). */
      unsigned int plate_refinement_levels   = 0;
      double       plate_refinement_distance = 0;
      /** > 0: each interface cell is refined until its longest edge is at
       *  most this [µm] (halved per plate level near a plate), max_level
       *  capping it; 0: every interface cell goes to max_level. */
      double interface_cell_size = 0;
      /** The free energy (bulk, gradient and plate terms). */
      std::shared_ptr<const FreeEnergy> energy =
        std::make_shared<GenericDoubleWell>(1, 1, 0, 1);
      /** The free energy on cells of the far medium (energy_on()): the
       *  obstacle with a stiffer medium well, so that the medium away from
       *  the interface holds less of the bulk shift. Null: energy
       *  everywhere. */
      std::shared_ptr<const FreeEnergy> far_medium_energy;
      /** The mobility M + K_t s(phi^n)^2 of the flux. */
      Mobility mobility;
      /** Contact-line mobility Gamma_w; 0: static wetting condition. */
      double       contact_line_mobility = 0;
      unsigned int degree                = 1;
      /** The time scheme of step(dt) (create_time_scheme). */
      std::string scheme = "implicit";
      /** "direct" (KLU), "mumps" or "amg" (GMRES with the AMG block
       *  preconditioner, BlockPreconditioner). */
      std::string linear_solver = "direct";
      /** Keep the LU factors of an earlier Jacobian and solve by GMRES
       *  preconditioned with them; refactorise when GMRES slows down. */
      bool reuse_factorisation = true;
      /** Test a Newton update with the LU factors already in place before
       *  factorising the new Jacobian (simplified-Newton acceptance). */
      bool         simplified_newton_test = false;
      double       newton_tolerance       = 1e-9;
      unsigned int max_newton             = 12;
    };

    /** Result of one attempted time step. */
    struct StepInfo
    {
      bool         converged         = false;
      unsigned int newton_iterations = 0;
      unsigned int linear_iterations = 0;
      /** Newton updates accepted with the stored factors (the simplified
       *  Newton test): factorisations saved. */
      unsigned int simplified_updates = 0;
      double       residual           = 0;
      /** Why Newton stopped without converging (empty if it converged). */
      std::string failure;
      /** Wall time [s] spent in assembly and in the linear solves. */
      double assembly_seconds = 0, solve_seconds = 0;
    };

    /**
     * Explicit transport terms of one step, added to the phi equation
     *   d phi/dt + div(phi v) = div(M grad mu) + source
     * as int phi^{n+1} v . grad psi + int source psi (no boundary flux of phi,
     * so int phi changes by exactly dt int source). Values at the points of
     * cell_quadrature() of every locally owned cell, indexed by
     * active_cell_index() * n_q + q. Empty vectors: no such term.
     */
    template <int dim>
    struct Transport
    {
      std::vector<double>                 source;
      std::vector<dealii::Tensor<1, dim>> velocity;
      /** Ratio b^n / b^{n+1} of the old to the new plate gap when the mesh
       *  was stretched between the plates for this step (ALE): the old mass
       *  term integrated on the new mesh carries it. */
      double old_mass_scale = 1.0;
    };

    /** Shape measures of the phi = 1/2 surface (docs/model.md §4.2), all ranks.
     */
    struct ShapeMeasures
    {
      std::optional<double> R1, R_neck, R2, r_contact_top, r_contact_bottom;
      /** Axisymmetric: volume pi int r(z)^2 dz enclosed by the outermost
       *  phi = 1/2 contour (the sharp-interface volume; int phi differs by
       *  the O(eps/R) amount dissolved in the bulk phases). */
      std::optional<double> enclosed_volume;
      /** (r, z) points of the phi = 1/2 contour (2D only). */
      std::vector<std::array<double, 2>> contour;
    };

    /**
     * Mixed (phi, mu) Cahn-Hilliard equation
     *   d phi/dt = div(M grad mu),
     *   mu = f'(phi) - kappa Lap phi,
     * with M grad mu . n = 0 everywhere, kappa d_n phi = 0 on the outer wall
     * and the axis, and on the plates the wetting condition
     *   kappa d_n phi + f_w'(phi) + (1/Gamma_w) d phi/dt = 0.
     * f and f_w come from the FreeEnergy of the settings; the time
     * discretisation from a TimeScheme (backward Euler, convex splitting,
     * BDF2: coefficients of d phi/dt, splitting and Newton predictor), each
     * step solved by Newton on the mixed system (docs/numerics.md).
     * In axisymmetric mode every integral carries the weight r (x = r,
     * y = z); reported volumes and energies include the 2 pi.
     */
    template <int dim>
    class CahnHilliard
    {
    public:
      using Vector = dealii::TrilinosWrappers::MPI::Vector;

      CahnHilliard(const MPI_Comm comm, const CahnHilliardSettings &settings);

      /** Coarse mesh refined globally to min_level, DoFs distributed. */
      void
      make_mesh();

      /**
       * Interpolate phi0 (mu = 0), refining at the interface up to
       * max_level and interpolating again on every new mesh.
       */
      void
      set_initial_condition(const dealii::Function<dim> &phi0);

      /**
       * One step of size dt of @p scheme from the current state
       * (phi^n, mu^n), Newton started from the scheme's predictor. On success
       * the new state is current and the old ones are kept for the error
       * estimate; on failure the state is unchanged. The scheme's history is
       * not changed (TimeScheme::accept books an accepted step).
       */
      StepInfo
      step(double dt, const TimeScheme &scheme);
      /** One step of the scheme named in the settings, as a first step. */
      StepInfo
      step(double dt);

      /** Replace the new state by the old one (reject the last step). */
      void
      reject_step();

      /** Refine at the interface, coarsen elsewhere, transfer phi^n,
       *  phi^{n-1}; restores the volume exactly (see docs/numerics.md). */
      void
      adapt_mesh();

      /** Choose the cells of the far medium anew from the current state
       *  (energy_on()). Until the next call, or the next change of the mesh
       *  or of the initial condition, every step and energy() use that
       *  choice, so each step minimises one fixed functional. */
      void
      update_far_medium();
      /** Does the free energy have a far medium (far_medium_energy)? */
      bool
      has_far_medium() const
      {
        return settings.far_medium_energy != nullptr;
      }

      /** int phi (x 2 pi in axisymmetric mode). */
      double
      volume() const;
      /** Volume of the tissue region phi > (c_alpha + c_beta)/2 (x 2 pi in
       *  axisymmetric mode), integrated over the region the finite-element
       *  phi encloses with immersed quadratures on the cut cells. */
      double
      tissue_region_volume() const;
      /** Free energy F (x 2 pi in axisymmetric mode). */
      double
      energy() const;
      /** max |phi - phi_old| over the owned DoFs of phi (all ranks). */
      double
      max_change() const;
      /** max |phi - phi_pred| over the owned DoFs of phi (all ranks),
       *  phi_pred the extrapolation @p e of the last states. */
      double
      max_deviation_from(const Extrapolation &e) const;
      /** The free energy of the core. */
      const FreeEnergy &
      free_energy() const
      {
        return *settings.energy;
      }
      ShapeMeasures
      shape_measures() const;

      /** Write solution_NNNN.vtu/.pvtu into directory; returns the pvtu name.
       */
      std::string
      write_output(
        const std::string                                 &directory,
        unsigned int                                       counter,
        double                                             time,
        const std::function<void(dealii::DataOut<dim> &)> &more = {}) const;
      /** Write solution_NNNN.h5 (one file for all ranks, by parallel HDF5)
       *  into directory, add its entry to @p entries and write
       *  solution.xdmf (ParaView opens it) listing them all. */
      void
      write_hdf5_output(
        const std::string                                 &directory,
        unsigned int                                       counter,
        double                                             time,
        std::vector<dealii::XDMFEntry>                    &entries,
        const std::function<void(dealii::DataOut<dim> &)> &more = {}) const;

      /** L2 error of component c (0 phi, 1 mu), r-weighted in
       *  axisymmetric mode (without 2 pi). */
      double
      l2_error(const dealii::Function<dim> &exact,
               unsigned int                 component) const;

      /** Transport terms for the following steps (kept until replaced). */
      void
      set_transport(Transport<dim> transport)
      {
        this->transport = std::move(transport);
      }
      /** Quadrature of the cell integrals (for Transport values). */
      const dealii::Quadrature<dim> &
      cell_quadrature() const
      {
        return quadrature;
      }
      /** int source dV of @p transport (x 2 pi in axisymmetric mode). */
      double
      integrate_source(const std::vector<double> &source) const;

      /**
       * Move the plates to gap @p new_gap by stretching the mesh affinely in
       * z (z -> z new_gap / gap); the nodal values stay, so the step that
       * follows must carry Transport::old_mass_scale = gap / new_gap and the
       * mesh velocity in its velocity (v = u - w, w = z d(gap)/dt / gap).
       */
      void
      stretch_gap(double new_gap);
      double
      plate_gap() const
      {
        return settings.plate_gap;
      }

      const dealii::DoFHandler<dim> &
      get_dof_handler() const
      {
        return dof_handler;
      }
      const dealii::parallel::distributed::Triangulation<dim> &
      get_triangulation() const
      {
        return triangulation;
      }
      /** Optional manufactured sources g_phi, g_mu added to the phi and mu
       *  equations: d phi/dt - div(M grad mu) = g_phi, mu - f' + kappa Lap
       *  phi = g_mu (only for verification). */
      std::function<double(const dealii::Point<dim> &)> source_phi, source_mu;

      unsigned int
      n_cells() const
      {
        return triangulation.n_global_active_cells();
      }
      unsigned int
      n_dofs() const
      {
        return dof_handler.n_dofs();
      }
      /** Change the interface refinement level (before the initial state). */
      void
      set_max_level(const unsigned int level)
      {
        settings.max_level = level;
      }
      /** Smallest vertex distance of the active cells (global). */
      double
      min_cell_size() const;
      /** Longest edge of the active cells (global). */
      double
      max_cell_edge() const;
      const Vector &
      current_solution() const
      {
        return solution;
      }
      MPI_Comm
      communicator() const
      {
        return mpi_communicator;
      }

      /**
       * @name The DAE of the implicit scheme, for an external integrator
       * (SUNDIALS IDA, IdaStepper): F(t, y, y') = 0 with y = (phi, mu), the
       * phi rows phi' - div(M grad mu) and the mu rows mu - f' + kappa Lap phi
       * with the plates' wetting and friction terms, on the current mesh.
       * Vectors are owned (not ghosted).
       */
      /** A zero vector of the owned layout. */
      Vector
      owned_vector() const;
      /** The owned DoFs of phi (the differential components). */
      dealii::IndexSet
      differential_components() const;
      /** F(y, y') into @p residual. */
      void
      dae_residual(const Vector &y, const Vector &y_dot, Vector &residual);
      /** Assemble dF/dy + alpha dF/dy' at (y, y'). */
      void
      dae_setup_jacobian(const Vector &y, const Vector &y_dot, double alpha);
      /** Solve the last assembled Jacobian for @p rhs; returns the linear
       *  iterations (1 for a direct solve). */
      unsigned int
      dae_solve_jacobian(const Vector &rhs, Vector &dst);
      /** Make @p y the current and @p y_old the old state (after an
       *  external integrator advanced the core). */
      void
      set_state(const Vector &y, const Vector &y_old);

      /**
       * @name Checkpoints (collective): the mesh and phi^n ... phi^{n-3}
       * through Triangulation::save() and SolutionTransfer serialization.
       */
      /** Write them into the directory @p slot (files mesh*). */
      void
      save_checkpoint(const std::string &slot);
      /** Replace mesh and states by those saved in @p slot; the plates are
       *  then @p gap apart and @p history says whether phi^{n-1} is a
       *  step's (has_history()). On as many ranks as saved or on another
       *  number (p4est repartitions). */
      void
      load_checkpoint(const std::string &slot, double gap, bool history);
      /** Does the state hold an accepted step's history? */
      bool
      has_history() const
      {
        return has_older;
      }
      /** Drop the kept factorisation and preconditioner, as a resumed run
       *  starts without them: a run that wrote a checkpoint goes on as one
       *  resumed from it would. */
      void
      forget_solver_state();

    private:
      /** Factorise the assembled matrix at the next direct solve instead of
       *  solving it by GMRES on older factors. */
      void
      request_refactorisation();

      /** phi, mu, rank and level of the cells and what @p more adds (the
       *  coupling terms' fields) into @p data_out, patches built; @p rank
       *  and @p level hold the cell data. */
      void
      fill_data_out(
        dealii::DataOut<dim>                              &data_out,
        dealii::Vector<float>                             &rank,
        dealii::Vector<float>                             &level,
        const std::function<void(dealii::DataOut<dim> &)> &more) const;
      /** The coarse mesh (GridGenerator or Mesh/File) at the initial gap. */
      void
      make_coarse_mesh();
      void
      setup_dofs();
      /** The Newton system of the current step (the residual only, into
       *  system_rhs, without @p with_matrix). */
      void
      assemble_newton_system(double dt, bool with_matrix = true);
      /** The block preconditioner's coefficients for a step of size dt. */
      void
      update_block_preconditioner(double dt);
      /** Returns the number of linear iterations (1 for a direct solve). */
      unsigned int
      solve_linear(Vector &update);
      /** @p update = the stored LU factors (of an earlier Jacobian on this
       *  mesh) applied to system_rhs; false if there are none. */
      bool
      solve_with_stored_factors(Vector &update);
      /** Mark cells for refinement (interface band) and coarsening. */
      bool
      mark_cells();
      /** The free energy on @p cell: far_medium_energy where phi stays
       *  within the band threshold of the medium on the cell and on its face
       *  neighbours (in the state of the last update_far_medium()), else
       *  energy. */
      const FreeEnergy &
      energy_on(const typename dealii::DoFHandler<dim>::active_cell_iterator
                  &cell) const;
      /** Far-medium flag of each active cell (by active_cell_index), from
       *  the state at the last update_far_medium(); empty: to be chosen from
       *  the current state at the next use. */
      mutable std::vector<unsigned char> far_medium_cells;
      /** far_medium_cells from the current state. */
      void
      choose_far_medium_cells() const;
      /** Weight of a quadrature point: r in axisymmetric mode, else 1. */
      double
      weight(const dealii::Point<dim> &p) const
      {
        return settings.axisymmetric ? p[0] : 1.0;
      }
      double
      geometric_factor() const;

      MPI_Comm                                          mpi_communicator;
      CahnHilliardSettings                              settings;
      dealii::parallel::distributed::Triangulation<dim> triangulation;
      dealii::FESystem<dim>                             fe;
      dealii::QGauss<dim>                               quadrature;
      Transport<dim>                                    transport;
      dealii::DoFHandler<dim>                           dof_handler;
      dealii::IndexSet locally_owned, locally_relevant;
      /** For each locally owned DoF: does it belong to phi? */
      std::vector<bool>                      owned_dof_is_phi;
      dealii::AffineConstraints<double>      constraints;
      dealii::TrilinosWrappers::SparseMatrix system_matrix;
      Vector                                 system_rhs;
      /** Ghosted: current (n+1 after a step), old (n), older (n-1),
       *  oldest (n-2, for the BDF2 error estimate). */
      Vector solution, old_solution, older_solution, oldest_solution;
      bool   has_older = false;
      /** d phi/dt, the treatment of f' and the flux of the current step
       *  (step()). */
      TimeDerivative  time_derivative;
      EnergyTreatment energy_treatment = EnergyTreatment::implicit;
      bool            explicit_flux    = false;
      /** The DAE of an external integrator is being assembled: the
       *  mobility at the new state instead of the old one. */
      bool dae_mode = false;
      /** Direct solver kept between Newton iterations and steps: symbolic
       *  factorisation once per mesh (cahn_hilliard_step.cc). */
      struct DirectSolverCache;
      std::shared_ptr<DirectSolverCache> direct_solver_cache;
      /** Linear solver "amg": the block preconditioner (set up per mesh,
       *  updated per step). */
      std::unique_ptr<BlockPreconditioner<dim>> block_preconditioner;
      /** Iteration limit of GMRES with the block preconditioner. */
      static constexpr unsigned int linear_max_iterations = 200;
      /** GMRES with block_preconditioner; returns the iterations. */
      unsigned int
      solve_linear_iterative(Vector &update);
    };
  } // namespace phase_field
} // namespace livebridge
