/**
 * @file
 * The Cahn-Hilliard core as a DAE F(t, y, y') = 0 for an external time
 * integrator: residual, Jacobian dF/dy + alpha dF/dy' and its solve, built
 * on the Newton assembly of the implicit step.
 */
#include <livebridge/phase_field/cahn_hilliard.h>

namespace livebridge
{
  namespace phase_field
  {
    using namespace dealii;

    template <int dim>
    typename CahnHilliard<dim>::Vector
    CahnHilliard<dim>::owned_vector() const
    {
      return Vector(locally_owned, mpi_communicator);
    }

    template <int dim>
    IndexSet
    CahnHilliard<dim>::differential_components() const
    {
      IndexSet phi_dofs(locally_owned.size());
      for (unsigned int k = 0; k < owned_dof_is_phi.size(); ++k)
        if (owned_dof_is_phi[k])
          phi_dofs.add_index(locally_owned.nth_index_in_set(k));
      phi_dofs.compress();
      return phi_dofs;
    }

    // The implicit step's assembly evaluates d phi/dt as a0 phi + a1 phi_old
    // and the contact-line friction as (phi - phi_old)/(m dt). With a0 =
    // alpha, a1 = -alpha, phi_old = y - y'/alpha and dt = 1/alpha both are
    // y', and the step's Jacobian is dF/dy + alpha dF/dy'.
    template <int dim>
    void
    CahnHilliard<dim>::dae_residual(const Vector &y,
                                    const Vector &y_dot,
                                    Vector       &residual)
    {
      Vector old = y;
      old.add(-1.0, y_dot);
      solution         = y;
      old_solution     = old;
      time_derivative  = TimeDerivative{1.0, -1.0, 0.0};
      energy_treatment = EnergyTreatment::implicit;
      explicit_flux    = false;
      dae_mode         = true;
      assemble_newton_system(1.0, false);
      dae_mode = false;
      residual = system_rhs;
      residual *= -1.0;
    }

    template <int dim>
    void
    CahnHilliard<dim>::dae_setup_jacobian(const Vector &y,
                                          const Vector &y_dot,
                                          const double  alpha)
    {
      Vector old = y;
      old.add(-1.0 / alpha, y_dot);
      solution         = y;
      old_solution     = old;
      time_derivative  = TimeDerivative{alpha, -alpha, 0.0};
      energy_treatment = EnergyTreatment::implicit;
      explicit_flux    = false;
      dae_mode         = true;
      assemble_newton_system(1.0 / alpha, true);
      dae_mode = false;
      update_block_preconditioner(1.0 / alpha);
      // IDA lags this Jacobian over its Newton iterations and steps: factor
      // it once, and each of its solves is one pair of triangular solves
      request_refactorisation();
    }

    template <int dim>
    unsigned int
    CahnHilliard<dim>::dae_solve_jacobian(const Vector &rhs, Vector &dst)
    {
      system_rhs = rhs;
      return solve_linear(dst);
    }

    template <int dim>
    void
    CahnHilliard<dim>::set_state(const Vector &y, const Vector &y_old)
    {
      solution     = y;
      old_solution = y_old;
      has_older    = false;
    }

    template class CahnHilliard<2>;
    template class CahnHilliard<3>;
  } // namespace phase_field
} // namespace livebridge
