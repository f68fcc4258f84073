#pragma once

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <livebridge/phase_field/free_energy.h>

#include <array>
#include <functional>
#include <memory>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    /**
     * Block preconditioner for the Newton systems of the mixed (phi, mu)
     * Cahn-Hilliard step, built from scalar algebraic multigrid (Trilinos
     * ML) so that the Krylov solve scales to 3D and many ranks.
     *
     * The Jacobian is J = [[a0 M, K_M], [-(kappa K + D), M]] (rows: phi,
     * mu; M mass, K stiffness, K_M the mobility-weighted stiffness, D the
     * f'' mass and wall terms, all r-weighted in axisymmetric mode). The
     * preconditioner is the block lower-triangular
     *   P = [[a0 M, 0], [J21, S~]],
     * with the Schur complement S = M + (kappa K + D)(a0 M)^{-1} K_M
     * replaced by the factorised form of Boyanova, Neytcheva et al.
     * (Bosch, Stoll, Benner for Cahn-Hilliard)
     *   S~ = (M + c (kappa K + D+)) M^{-1} (M + a K_M),  a c = 1/a0,
     *   a M_ref = c kappa,
     * which has S~'s leading term exactly and, for constant mobility and
     * D = 0, eigenvalues of S~^{-1} S in [1/2, 1] whatever dt and h.
     * Applying P^{-1} costs one inner solve each of M (CG, Jacobi),
     * M + a K_M and M + c (kappa K + D+) (CG, one ML V-cycle as
     * preconditioner), to a relative 1e-3, so the outer Krylov method is
     * FGMRES; one product with J (for J21 y1, which keeps D, the
     * wall terms and everything else of the row exact) and one with M.
     * D+ is the positive part of D at phi^n (bulk f'' and the plate terms);
     * the negative part (f'' < 0 in the interface when f is fully
     * implicit) and the advection terms are left out of S~; GMRES absorbs
     * them, at the price of more iterations when they dominate
     * (docs/numerics.md).
     */
    template <int dim>
    class BlockPreconditioner
    {
    public:
      using Vector = dealii::TrilinosWrappers::MPI::Vector;

      /** Coefficients of one time step. */
      struct Coefficients
      {
        double a0 = 1; ///< d phi/dt = a0 phi^{n+1} + ... [1/h]
        /** The mobility of the flux, at the tissue fraction of phi^n. */
        Mobility mobility;
        /** The free energy: kappa and the tissue fraction. */
        std::shared_ptr<const FreeEnergy> energy;
        /** f'' of the implicit free energy and the d/dphi of the plate
         *  terms (wetting, friction) as functions of phi; their positive
         *  parts at phi^n join kappa K in the second factor of S~. */
        std::function<double(double)> bulk_curvature, wall_curvature;
      };

      BlockPreconditioner(
        const dealii::parallel::distributed::Triangulation<dim> &tria,
        unsigned int                                             degree,
        bool                                                     axisymmetric);

      /**
       * New mesh: distribute the scalar DoFs and map the owned DoFs of each
       * component of @p system_dofs (FE_Q^2) onto them.
       */
      void
      setup(const dealii::DoFHandler<dim> &system_dofs);

      /**
       * Assemble M, M + a K_M, M + c kappa K for a step with mobility lagged
       * at @p old_solution (the system vector, ghosted) and build their AMG
       * hierarchies.
       */
      void
      update(const Coefficients &coefficients, const Vector &old_solution);

      /** The Newton matrix, for the J21 product (set before vmult). */
      void
      set_jacobian(const dealii::TrilinosWrappers::SparseMatrix &jacobian)
      {
        this->jacobian = &jacobian;
      }

      /** dst = P^{-1} src (system vectors, owned). */
      void
      vmult(Vector &dst, const Vector &src) const;

      /** Relative tolerance of the inner CG solves. 1e-3 measured fastest
       *  against 1e-1 and 1e-2 (single V-cycles: outer iterations grow
       *  with refinement), docs/numerics.md. */
      static constexpr double inner_tolerance = 1e-3;
      /** Inner CG iterations and solves so far (statistics). */
      mutable unsigned long long inner_iterations = 0, inner_solves = 0;

    private:
      /** Copy component @p c of the system vector into a scalar vector. */
      void
      extract(const Vector &system, unsigned int c, Vector &scalar) const;
      /** Write a scalar vector into component @p c of the system vector. */
      void
      insert(const Vector &scalar, unsigned int c, Vector &system) const;

      const dealii::parallel::distributed::Triangulation<dim> &triangulation;
      const bool                                               axisymmetric;
      dealii::FE_Q<dim>                                        fe;
      dealii::QGauss<dim>                                      quadrature;
      dealii::DoFHandler<dim>                                  scalar_dofs;
      const dealii::DoFHandler<dim>               *system_dofs = nullptr;
      dealii::AffineConstraints<double>            constraints;
      dealii::IndexSet                             owned, relevant;
      dealii::TrilinosWrappers::SparseMatrix       mass, h_mobility, h_gradient;
      dealii::TrilinosWrappers::PreconditionJacobi jacobi_mass;
      dealii::TrilinosWrappers::PreconditionAMG    amg_mobility, amg_gradient;
      /** Per component: local position in the owned system vector and in
       *  the owned scalar vector of every owned DoF of that component. */
      std::array<std::vector<std::pair<unsigned int, unsigned int>>, 2> map;
      const dealii::TrilinosWrappers::SparseMatrix *jacobian = nullptr;
      double                                        a0       = 1;
      /** Work vectors (owned). */
      mutable Vector r1, r2, y1, y2, t1, t2, system_work, system_product;
    };
  } // namespace phase_field
} // namespace livebridge
