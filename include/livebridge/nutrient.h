#pragma once

#include <deal.II/base/parameter_handler.h>

#include <livebridge/biology.h>
#include <livebridge/coupling_term.h>
#include <livebridge/scalar_field.h>

#include <set>

namespace livebridge
{
  class SceneParameters;

  /** Parameters of the nutrient field ("Nutrient" section). */
  struct NutrientParameters
  {
    /** Diffusivity of the medium relative to the tissue [-]. */
    double medium_diffusivity_ratio = 1000.0;

    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * Quasi-static nutrient and the growth it allows (docs/model.md §3):
   *   0 = div(D(phi) grad c) - phi c / lambda^2   in the domain,
   *   D(phi) = beta / (beta phi + 1 - phi), the harmonic mixture (beta:
   * Nutrient/Medium diffusivity ratio; the stirred medium resupplies nutrient
   * much faster than diffusion through dense tissue, so c ~ 1 at the tissue
   *            surface as the cylinder model assumes),
   *   c = 1                            on the far boundary,
   *   d_n c = 0                        on the plates (and the axis),
   * so c decays over the penetration length lambda (Biology/Proliferation
   * depth) inside the tissue, and the growth source is
   *   Gamma = alpha s^2 (3 - 2 s) c,   alpha = 1/t_d,
   * s = phi clamped to [0, 1] (growth_density).
   * For a bridge of radius R >> lambda, int Gamma = alpha 2 pi R b lambda:
   * the cylinder model's growth term. Dimension-templated; with
   * @p axisymmetric (dim = 2) every integral is r-weighted and reported
   * integrals include the 2 pi. Q_p elements, CG + AMG (Trilinos ML).
   */
  template <int dim>
  class NutrientSolver : public ScalarField<dim>
  {
  public:
    using Vector = typename ScalarField<dim>::Vector;

    /**
     * @param far_boundary_ids boundaries where c = 1 (the medium)
     */
    NutrientSolver(
      const dealii::parallel::distributed::Triangulation<dim> &tria,
      const BiologyParameters                                 &biology,
      const NutrientParameters                                &parameters,
      bool                                                     axisymmetric,
      const std::set<dealii::types::boundary_id>              &far_boundary_ids,
      unsigned int                                             degree = 1);

    /**
     * Solve for c given the tissue fraction: component @p component of the
     * ghosted FE field @p phase on @p phase_dof (same triangulation).
     * An optional source f is added to the right-hand side (verification:
     * -div(D grad c) + phi c / lambda^2 = f). Returns CG iterations.
     */
    unsigned int
    solve(const dealii::DoFHandler<dim> &phase_dof,
          const Vector                  &phase,
          unsigned int                   component,
          const dealii::Function<dim>   *source = nullptr);

    /** The growth law: Gamma [1/h] at tissue fraction phi and nutrient c,
     *  alpha s^2 (3 - 2 s) max(c, 0), s = phi clamped to [0, 1]. */
    static double
    growth_density(double alpha, double phi, double c);

    /** Gamma at the points of @p quadrature of every locally owned cell of
     *  @p phase_dof, indexed by active_cell_index() * n_q + q. */
    void
    growth_at(const dealii::DoFHandler<dim> &phase_dof,
              const Vector                  &phase,
              const dealii::Quadrature<dim> &quadrature,
              std::vector<double>           &growth) const;

    /** int Gamma dV [µm^3/h] (with 2 pi in axisymmetric mode). */
    double
    total_growth_rate(const dealii::DoFHandler<dim> &phase_dof,
                      const Vector                  &phase,
                      unsigned int                   component) const;

  private:
    const BiologyParameters  biology;
    const NutrientParameters parameters;
  };

  /**
   * Growth in the nutrient-rich rim as a coupling term of the living bridge
   * (Biology/Growth): before a phase-field step it solves the quasi-static
   * nutrient on phi^n and adds the growth source Gamma of
   * NutrientSolver::growth_density to the step's source; an accepted step
   * books dt int Gamma as grown volume. Parameters: the Biology section
   * (Doubling time, Proliferation depth) and the Nutrient section.
   */
  template <int dim>
  class NutrientGrowth : public CouplingTerm<dim>
  {
  public:
    NutrientGrowth(const SceneParameters          &parameters,
                   phase_field::CahnHilliard<dim> &ch);

    std::string
    name() const override
    {
      return "nutrient growth";
    }
    void
    prepare(StepContext<dim> &step) override;
    void
    accept() override;
    void
    reject() override;
    void
    mesh_changed() override
    {
      needs_setup = true;
    }
    void
    add_books(CouplingBooks &books) const override
    {
      books.grown_volume += grown;
    }
    /** The nutrient c (of the medium's level) on phi^n as `nutrient_c`
     *  and the growth rate Gamma [1/h] per cell (mean over its quadrature
     *  points) as `growth_rate_per_h`. */
    void
    add_output(dealii::DataOut<dim>   &data_out,
               const StepContext<dim> &step) override;
    void
    forget_solver_state() override
    {
      nutrient.forget_solver_state();
    }
    void
    save(CheckpointOut &ar) const override;
    void
    load(CheckpointIn &ar) override;

  private:
    /** Solve c on phi^n (setting the field up after a mesh change) and
     *  return Gamma at the quadrature points. */
    std::vector<double>
    solve_growth();

    phase_field::CahnHilliard<dim> &ch;
    NutrientSolver<dim>             nutrient;
    /** Gamma per cell for the output being written. */
    dealii::Vector<float> cell_growth;
    /** Gamma at the quadrature points of the step prepared for an output. */
    std::vector<double> output_growth;
    bool                needs_setup = true;
    /** Volume grown in accepted steps, and in the prepared one [µm^3]. */
    double grown = 0, pending = 0;
  };
} // namespace livebridge
