#pragma once

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <livebridge/mechanics.h>

#include <set>

namespace livebridge
{
  /** Parameters of the tissue flow ("Flow" section). */
  struct DarcyParameters
  {
    /** Darcy permeability K [µm^2/(kPa h)]; 0: derive from the viscosity. */
    double permeability = 0.0;
    /** Length that relaxes in eta R/sigma when K is derived [µm]. */
    double reference_radius = 100.0;

    void
    declare(dealii::ParameterHandler &prm);

    /**
     * K in code units (µm, h, kPa = mN/m/µm). Derived: a capillary pressure
     * sigma/R drives u ~ K sigma/R^2 over R, so the relaxation time R^3/(K
     * sigma) equals the viscous eta R/sigma for K = R^2/eta.
     */
    double
    effective_permeability(const MechanicsParameters &mechanics) const;
  };

  /**
   * Darcy flow of the tissue-medium mixture (DESIGN.md §3):
   *   u = -K (grad p - mu grad phi),   div u = Gamma,
   * with u.n = 0 on the plates (natural), p = 0 on the far boundary. The
   * pressure solves
   *   int K grad p . grad q = int Gamma q + int K mu grad phi . grad q
   * (r-weighted with @p axisymmetric), Q_p elements, CG + AMG.
   */
  template <int dim>
  class DarcySolver
  {
  public:
    using Vector = dealii::TrilinosWrappers::MPI::Vector;

    DarcySolver(const dealii::parallel::distributed::Triangulation<dim> &tria,
                double                                      permeability,
                bool                                        axisymmetric,
                const std::set<dealii::types::boundary_id> &far_boundary_ids,
                unsigned int                                degree = 1);

    void
    setup();

    /**
     * Solve for p given phi (component 0) and mu (component 1) of the
     * ghosted field @p phase on @p phase_dof, and the growth source
     * @p growth [1/h] (a function of position; nullptr: none). Returns the
     * CG iterations.
     */
    unsigned int
    solve(const dealii::DoFHandler<dim> &phase_dof,
          const Vector                  &phase,
          const dealii::Function<dim>   *growth);

    /** Velocity u at the points of @p cell's quadrature (for coupling). */
    void
    velocity(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &phase_cell,
      const dealii::DoFHandler<dim>                                &phase_dof,
      const Vector                                                 &phase,
      const dealii::Quadrature<dim>                                &quadrature,
      std::vector<dealii::Tensor<1, dim>>                          &u) const;

    /** Net outflow int_boundary u.n [µm^3/h] (with 2 pi if axisymmetric). */
    double
    boundary_outflow(const dealii::DoFHandler<dim> &phase_dof,
                     const Vector                  &phase) const;

    /** L2 error of p against @p exact (r-weighted, without 2 pi). */
    double
    l2_error(const dealii::Function<dim> &exact) const;

    const Vector &
    pressure() const
    {
      return p;
    }

  private:
    double
    weight(const dealii::Point<dim> &x) const
    {
      return axisymmetric ? x[0] : 1.0;
    }

    const dealii::parallel::distributed::Triangulation<dim> &tria;
    const double                                             K;
    const bool                                               axisymmetric;
    const std::set<dealii::types::boundary_id>               far_ids;
    dealii::FE_Q<dim>                                        fe;
    dealii::DoFHandler<dim>                                  dofs;
    dealii::AffineConstraints<double>                        constraints;
    dealii::TrilinosWrappers::SparseMatrix                   matrix;
    Vector                                                   p, rhs;
  };
} // namespace livebridge
