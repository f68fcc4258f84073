#pragma once

#include <functional>
#include <memory>

#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <deal.II/base/parameter_handler.h>

#include <livebridge/coupling_term.h>
#include <livebridge/mechanics.h>
#include <livebridge/scalar_field.h>

#include <set>

namespace livebridge
{
  class SceneParameters;

  /** Parameters of the tissue flow ("Flow" section). */
  struct DarcyParameters
  {
    /** Darcy permeability K [µm^2/(kPa h)]; 0: derive from the viscosity. */
    double permeability = 0.0;
    /** Length that relaxes in eta R/sigma when K is derived [µm]. */
    double reference_radius = 100.0;
    /** Keep the Korteweg force mu grad phi in u (explicit coupling). */
    bool korteweg = false;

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
   * Darcy flow of the tissue-medium mixture (docs/model.md §3.2):
   *   u = -K (grad p - mu grad phi),   div u = Gamma,
   * with u.n = 0 on the plates (natural), p = 0 on the far boundary. The
   * pressure solves
   *   int K grad p . grad q = int Gamma q + int K mu grad phi . grad q
   * (r-weighted with @p axisymmetric), Q_p elements, CG + AMG.
   */
  template <int dim>
  class DarcySolver : public ScalarField<dim>
  {
  public:
    using Vector = typename ScalarField<dim>::Vector;

    DarcySolver(const dealii::parallel::distributed::Triangulation<dim> &tria,
                double                                      permeability,
                bool                                        axisymmetric,
                const std::set<dealii::types::boundary_id> &far_boundary_ids,
                unsigned int                                degree = 1);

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

    /**
     * The same with the source given at the points of @p quadrature of
     * every locally owned cell, indexed by active_cell_index() * n_q + q
     * (empty: none), and the Korteweg term only if @p korteweg.
     */
    unsigned int
    solve(const dealii::DoFHandler<dim> &phase_dof,
          const Vector                  &phase,
          const std::vector<double>     &source,
          const dealii::Quadrature<dim> &quadrature,
          bool                           korteweg);

    /** K [µm^2/(kPa h)]. */
    double
    permeability() const
    {
      return K;
    }

    /** Velocity u at the points of @p quadrature on @p phase_cell. */
    void
    velocity(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &phase_cell,
      const dealii::DoFHandler<dim>                                &phase_dof,
      const Vector                                                 &phase,
      const dealii::Quadrature<dim>                                &quadrature,
      std::vector<dealii::Tensor<1, dim>>                          &u) const;

    /**
     * u at the points of @p quadrature of every locally owned cell of
     * @p phase_dof, indexed by active_cell_index() * n_q + q (the layout of
     * the source in solve()); the Korteweg term only if @p korteweg.
     */
    void
    velocity(const dealii::DoFHandler<dim>       &phase_dof,
             const Vector                        &phase,
             const dealii::Quadrature<dim>       &quadrature,
             bool                                 korteweg,
             std::vector<dealii::Tensor<1, dim>> &u) const;

    const Vector &
    pressure() const
    {
      return this->solution();
    }

  private:
    unsigned int
    assemble_and_solve(
      const dealii::DoFHandler<dim> &phase_dof,
      const Vector                  &phase,
      const dealii::Quadrature<dim> &quadrature,
      const std::function<
        double(unsigned int, const dealii::Point<dim> &, std::size_t)> &source,
      bool korteweg);

    const double K;
  };
  /**
   * Darcy flow of the tissue as a coupling term of the living bridge
   * (Model/Flow = darcy): once growth and films have set the source, it
   * solves the pressure with div u = Gamma - s_film on phi^n, mu^n and sets
   * the advecting velocity u = -K (grad p - mu grad phi) (the Korteweg part
   * only with Flow/Korteweg). Parameters: the Flow section and
   * Mechanics/Viscosity (through the permeability K).
   */
  template <int dim>
  class DarcyFlow : public CouplingTerm<dim>
  {
  public:
    DarcyFlow(const SceneParameters          &parameters,
              phase_field::CahnHilliard<dim> &ch);

    std::string
    name() const override
    {
      return "darcy flow";
    }
    void
    prepare(StepContext<dim> &step) override;
    void
    mesh_changed() override
    {
      needs_setup = true;
    }
    /** The pressure p [kPa] as `darcy_pressure_kPa` and the velocity u
     *  [µm/h] of the step prepared for the output as the vector
     *  `darcy_velocity_um_per_h` (its cell-wise L2 projection onto
     *  discontinuous Q_k, k the phase field's degree). */
    void
    add_output(dealii::DataOut<dim>   &data_out,
               const StepContext<dim> &step) override;
    void
    forget_solver_state() override
    {
      darcy.forget_solver_state();
    }

  private:
    phase_field::CahnHilliard<dim> &ch;
    DarcySolver<dim>                darcy;
    const bool                      korteweg;
    bool                            needs_setup = true;
    /** The velocity of an output on discontinuous Q_k^dim. */
    std::unique_ptr<dealii::FESystem<dim>>             velocity_fe;
    dealii::DoFHandler<dim>                            velocity_dofs;
    dealii::LinearAlgebra::distributed::Vector<double> velocity_field;
  };
} // namespace livebridge
