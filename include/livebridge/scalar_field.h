#pragma once

#include <deal.II/base/function.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <set>

namespace livebridge
{
  /**
   * A scalar Q_p field on the phase-field mesh with a constant Dirichlet
   * value on some boundaries and natural conditions elsewhere, solved as
   * an SPD system by CG + AMG (Trilinos ML). The common part of the
   * quasi-static fields (nutrient, Darcy pressure); derived classes
   * assemble matrix and rhs. With @p axisymmetric (dim = 2) integrals are
   * r-weighted.
   */
  template <int dim>
  class ScalarField
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    ScalarField(const dealii::parallel::distributed::Triangulation<dim> &tria,
                bool                                        axisymmetric,
                const std::set<dealii::types::boundary_id> &dirichlet_ids,
                double                                      dirichlet_value,
                unsigned int                                degree);

    /** Distribute DoFs, build constraints and the matrix (every remesh). */
    void
    setup();

    /** Drop the AMG hierarchy kept from earlier solves: the next solve
     *  builds it on its own matrix, as a run resumed here would. */
    void
    forget_solver_state()
    {
      amg.reset();
    }

    /** L2 error against @p exact (r-weighted, without 2 pi). */
    double
    l2_error(const dealii::Function<dim> &exact) const;

    /** The ghosted solution. */
    const Vector &
    solution() const
    {
      return field;
    }
    const dealii::DoFHandler<dim> &
    dof_handler() const
    {
      return dofs;
    }

  protected:
    /**
     * Solve matrix x = rhs by CG + AMG into the field; CG iterations. The
     * AMG hierarchy is built on the first matrix after setup() and kept for
     * the later solves on that mesh: it preconditions a nearby SPD matrix
     * as well (only the CG count changes, not the tolerance). CG starts
     * from zero. @p matrix_assembled: the matrix was assembled into for
     * this solve (false: only the rhs).
     */
    unsigned int
    solve_assembled_system(bool matrix_assembled = true);

    /** The cell of @p other (same triangulation) matching @p cell. */
    typename dealii::DoFHandler<dim>::active_cell_iterator
    matching_cell(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
      const dealii::DoFHandler<dim>                                &other) const
    {
      return {&tria, cell->level(), cell->index(), &other};
    }

    /** Quadrature weight factor: r in axisymmetric mode, else 1. */
    double
    weight(const dealii::Point<dim> &x) const
    {
      return axisymmetric ? x[0] : 1.0;
    }
    /** 2 pi in axisymmetric mode, else 1 (for reported integrals). */
    double
    revolution_factor() const;

    const dealii::parallel::distributed::Triangulation<dim> &tria;
    const bool                                               axisymmetric;
    const std::set<dealii::types::boundary_id>               dirichlet_ids;
    const double                                             dirichlet_value;
    dealii::FE_Q<dim>                                        fe;
    dealii::DoFHandler<dim>                                  dofs;
    dealii::AffineConstraints<double>                        constraints;
    dealii::TrilinosWrappers::SparseMatrix                   matrix;
    Vector                                                   field, rhs;
    /** The AMG hierarchy of this mesh (reset by setup()), built on the
     *  matrix of an earlier solve. */
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg;
    /** CG iterations of the first solve with the present hierarchy. */
    unsigned int amg_fresh_iterations = 0;
  };
} // namespace livebridge
