#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/numerics/data_component_interpretation.h>
#include <deal.II/numerics/vector_tools.h>

#include <livebridge/darcy.h>
#include <livebridge/scene_parameters.h>

namespace livebridge
{
  using namespace dealii;

  void
  DarcyParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow");
    prm.add_parameter("Permeability",
                      permeability,
                      "[µm^2/(kPa h)] Darcy permeability K of u = -K (grad p "
                      "- mu grad phi). 0 derives it from Mechanics/Viscosity "
                      "as K = R_ref^2/eta, so that an aggregate of radius "
                      "R_ref relaxes in about eta R_ref/sigma (1 h for eta = "
                      "2e5 Pa s, sigma = 6 mN/m, R_ref = 100 µm).",
                      Patterns::Double(0.0, 1.0e15));
    prm.add_parameter("Reference radius",
                      reference_radius,
                      "[µm] R_ref of the derived permeability.",
                      Patterns::Double(1.0e-3, 1.0e5));
    prm.add_parameter(
      "Korteweg force",
      korteweg,
      "true: u = -K (grad p - mu grad phi) (docs/model.md §3.2); the capillary "
      "force is taken from the previous step (explicit), which is stable only "
      "for dt below about h^3/(K sigma) (about 1e-6 h at h = 1 µm). false "
      "(default): u = -K grad p carries only the growth and film flow, and "
      "the capillary relaxation is left to the Cahn-Hilliard flux M grad mu "
      "(Phase field/Korteweg mobility = true adds K s^2 to M, the same "
      "Korteweg flux taken implicitly); see docs/model.md.",
      Patterns::Bool());
    prm.leave_subsection();
  }

  double
  DarcyParameters::effective_permeability(
    const MechanicsParameters &mechanics) const
  {
    if (permeability > 0)
      return permeability;
    // Pa s -> kPa h
    const double eta = mechanics.viscosity / (1.0e3 * 3600.0);
    return reference_radius * reference_radius / eta;
  }

  template <int dim>
  DarcySolver<dim>::DarcySolver(
    const parallel::distributed::Triangulation<dim> &tria,
    const double                                     permeability,
    const bool                                       axisymmetric,
    const std::set<types::boundary_id>              &far_boundary_ids,
    const unsigned int                               degree)
      : ScalarField<dim>(tria, axisymmetric, far_boundary_ids, 0.0, degree)
      , K(permeability)
  {
  }

  template <int dim>
  unsigned int
  DarcySolver<dim>::solve(const DoFHandler<dim> &phase_dof,
                          const Vector          &phase,
                          const Function<dim>   *growth)
  {
    return assemble_and_solve(
      phase_dof,
      phase,
      QGauss<dim>(this->fe.degree + 2),
      [growth](unsigned int, const Point<dim> &x, std::size_t) {
        return growth ? growth->value(x) : 0.0;
      },
      true);
  }

  template <int dim>
  unsigned int
  DarcySolver<dim>::solve(const DoFHandler<dim>     &phase_dof,
                          const Vector              &phase,
                          const std::vector<double> &source,
                          const Quadrature<dim>     &quadrature,
                          const bool                 korteweg)
  {
    return assemble_and_solve(
      phase_dof,
      phase,
      quadrature,
      [&source](unsigned int q, const Point<dim> &, std::size_t first) {
        return source.empty() ? 0.0 : source[first + q];
      },
      korteweg);
  }

  template <int dim>
  unsigned int
  DarcySolver<dim>::assemble_and_solve(
    const DoFHandler<dim> &phase_dof,
    const Vector          &phase,
    const Quadrature<dim> &quadrature,
    const std::function<double(unsigned int, const Point<dim> &, std::size_t)>
              &source,
    const bool korteweg)
  {
    // K grad p . grad q does not depend on the phase: the matrix (and its
    // AMG hierarchy) is assembled once per mesh, each solve after the first
    // assembles the rhs only
    const bool assemble_matrix = !this->amg;
    // the local matrix is needed for the rhs only where constraints are
    // inhomogeneous
    const bool local_matrix =
      assemble_matrix || this->constraints.has_inhomogeneities();
    if (assemble_matrix)
      this->matrix = 0;
    this->rhs = 0;
    FEValues<dim>                        fv(this->fe,
                     quadrature,
                     update_values | update_gradients |
                       update_quadrature_points | update_JxW_values);
    FEValues<dim>                        fv_phase(phase_dof.get_fe(),
                           quadrature,
                           update_values | update_gradients);
    const FEValuesExtractors::Scalar     phi_x(0), mu_x(1);
    const unsigned int                   n = this->fe.n_dofs_per_cell();
    FullMatrix<double>                   cell_matrix(n, n);
    dealii::Vector<double>               cell_rhs(n);
    std::vector<double>                  mu(quadrature.size());
    std::vector<Tensor<1, dim>>          grad_phi(quadrature.size());
    std::vector<types::global_dof_index> indices(n);
    std::vector<double> phase_local(phase_dof.get_fe().n_dofs_per_cell());
    for (const auto &cell : this->dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          if (korteweg)
            {
              const auto phase_cell = this->matching_cell(cell, phase_dof);
              fv_phase.reinit(phase_cell);
              phase_cell->get_dof_values(phase,
                                         phase_local.begin(),
                                         phase_local.end());
              fv_phase[mu_x].get_function_values_from_local_dof_values(
                phase_local, mu);
              fv_phase[phi_x].get_function_gradients_from_local_dof_values(
                phase_local, grad_phi);
            }
          cell_matrix = 0;
          cell_rhs    = 0;
          const std::size_t first =
            cell->active_cell_index() * quadrature.size();
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const Point<dim>    &x = fv.quadrature_point(q);
              const double         w = this->weight(x) * fv.JxW(q);
              const double         G = source(q, x, first);
              const Tensor<1, dim> force =
                korteweg ? K * mu[q] * grad_phi[q] : Tensor<1, dim>();
              for (unsigned int i = 0; i < n; ++i)
                {
                  if (local_matrix)
                    for (unsigned int j = 0; j < n; ++j)
                      cell_matrix(i, j) +=
                        w * K * fv.shape_grad(i, q) * fv.shape_grad(j, q);
                  cell_rhs(i) += w * (G * fv.shape_value(i, q) +
                                      force * fv.shape_grad(i, q));
                }
            }
          cell->get_dof_indices(indices);
          if (assemble_matrix)
            this->constraints.distribute_local_to_global(
              cell_matrix, cell_rhs, indices, this->matrix, this->rhs);
          else if (local_matrix)
            // the local matrix carries the inhomogeneities into the rhs
            this->constraints.distribute_local_to_global(cell_rhs,
                                                         indices,
                                                         this->rhs,
                                                         cell_matrix);
          else
            this->constraints.distribute_local_to_global(cell_rhs,
                                                         indices,
                                                         this->rhs);
        }
    return this->solve_assembled_system(assemble_matrix);
  }

  template <int dim>
  void
  DarcySolver<dim>::velocity(
    const typename DoFHandler<dim>::active_cell_iterator &phase_cell,
    const DoFHandler<dim>                                &phase_dof,
    const Vector                                         &phase,
    const Quadrature<dim>                                &quadrature,
    std::vector<Tensor<1, dim>>                          &u) const
  {
    FEValues<dim> fv(this->fe, quadrature, update_gradients);
    FEValues<dim> fv_phase(phase_dof.get_fe(),
                           quadrature,
                           update_values | update_gradients);
    fv.reinit(this->matching_cell(phase_cell, this->dofs));
    fv_phase.reinit(phase_cell);
    std::vector<Tensor<1, dim>> grad_p(quadrature.size()),
      grad_phi(quadrature.size());
    std::vector<double> mu(quadrature.size());
    fv.get_function_gradients(this->field, grad_p);
    fv_phase[FEValuesExtractors::Scalar(0)].get_function_gradients(phase,
                                                                   grad_phi);
    fv_phase[FEValuesExtractors::Scalar(1)].get_function_values(phase, mu);
    u.resize(quadrature.size());
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      u[q] = -K * (grad_p[q] - mu[q] * grad_phi[q]);
  }

  template <int dim>
  void
  DarcySolver<dim>::velocity(const DoFHandler<dim>       &phase_dof,
                             const Vector                &phase,
                             const Quadrature<dim>       &quadrature,
                             const bool                   korteweg,
                             std::vector<Tensor<1, dim>> &u) const
  {
    const unsigned int          nq = quadrature.size();
    FEValues<dim>               fv(this->fe, quadrature, update_gradients);
    FEValues<dim>               fv_phase(phase_dof.get_fe(),
                           quadrature,
                           update_values | update_gradients);
    std::vector<Tensor<1, dim>> grad_p(nq), grad_phi(nq);
    std::vector<double>         mu(nq);
    u.assign(std::size_t(this->tria.n_active_cells()) * nq, Tensor<1, dim>());
    for (const auto &cell : this->dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_gradients(this->field, grad_p);
          if (korteweg)
            {
              fv_phase.reinit(this->matching_cell(cell, phase_dof));
              fv_phase[FEValuesExtractors::Scalar(0)].get_function_gradients(
                phase, grad_phi);
              fv_phase[FEValuesExtractors::Scalar(1)].get_function_values(phase,
                                                                          mu);
            }
          const std::size_t first = cell->active_cell_index() * nq;
          for (unsigned int q = 0; q < nq; ++q)
            u[first + q] =
              -K * (korteweg ? grad_p[q] - mu[q] * grad_phi[q] : grad_p[q]);
        }
  }

  template <int dim>
  DarcyFlow<dim>::DarcyFlow(const SceneParameters          &p,
                            phase_field::CahnHilliard<dim> &ch)
      : ch(ch)
      , darcy(ch.get_triangulation(),
              p.flow.effective_permeability(p.mechanics),
              p.geometry.axisymmetric(),
              {phase_field::boundary::outer_wall},
              ch.get_dof_handler().get_fe().degree)
      , korteweg(p.flow.korteweg)
  {
  }

  template <int dim>
  void
  DarcyFlow<dim>::prepare(StepContext<dim> &step)
  {
    if (needs_setup)
      {
        darcy.setup();
        needs_setup = false;
      }
    const auto &dofs  = ch.get_dof_handler();
    const auto &phase = ch.current_solution();
    const auto &quad  = ch.cell_quadrature();
    darcy.solve(dofs, phase, step.transport.source, quad, korteweg);
    darcy.velocity(dofs, phase, quad, korteweg, step.transport.velocity);
  }

  template <int dim>
  void
  DarcyFlow<dim>::add_output(DataOut<dim>           &data_out,
                             const StepContext<dim> &step)
  {
    data_out.add_data_vector(darcy.dof_handler(),
                             darcy.pressure(),
                             "darcy_pressure_kPa");
    const auto &u = step.transport.velocity;
    if (u.empty())
      return;
    // u at the quadrature points, projected cell by cell onto DGQ_k^dim
    // (local mass matrices: no global solve, exact for u in DGQ_k)
    const auto        &quad = ch.cell_quadrature();
    const unsigned int nq   = quad.size();
    if (!velocity_fe)
      velocity_fe = std::make_unique<FESystem<dim>>(
        FE_DGQ<dim>(ch.get_dof_handler().get_fe().degree), dim);
    velocity_dofs.reinit(ch.get_triangulation());
    velocity_dofs.distribute_dofs(*velocity_fe);
    velocity_field.reinit(velocity_dofs.locally_owned_dofs(),
                          ch.communicator());
    FEValues<dim> fv(*velocity_fe, quad, update_values | update_JxW_values);
    const unsigned int n = velocity_fe->n_dofs_per_cell();
    FullMatrix<double> mass(n, n);
    Vector<double>     rhs(n), local(n);
    for (const auto &cell : velocity_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          mass                    = 0;
          rhs                     = 0;
          const std::size_t first = cell->active_cell_index() * nq;
          for (unsigned int q = 0; q < nq; ++q)
            for (unsigned int i = 0; i < n; ++i)
              {
                const unsigned int ci =
                  velocity_fe->system_to_component_index(i).first;
                const double vi = fv.shape_value(i, q) * fv.JxW(q);
                rhs(i) += u[first + q][ci] * vi;
                for (unsigned int j = 0; j < n; ++j)
                  if (velocity_fe->system_to_component_index(j).first == ci)
                    mass(i, j) += vi * fv.shape_value(j, q);
              }
          mass.gauss_jordan();
          mass.vmult(local, rhs);
          cell->set_dof_values(local, velocity_field);
        }
    velocity_field.compress(VectorOperation::insert);
    data_out.add_data_vector(
      velocity_dofs,
      velocity_field,
      std::vector<std::string>(dim, "darcy_velocity_um_per_h"),
      std::vector<DataComponentInterpretation::DataComponentInterpretation>(
        dim, DataComponentInterpretation::component_is_part_of_vector));
  }

  template class DarcySolver<2>;
  template class DarcySolver<3>;
  template class DarcyFlow<2>;
  template class DarcyFlow<3>;
} // namespace livebridge
