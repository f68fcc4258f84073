#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace livebridge
{
  class SceneParameters;

  namespace phase_field
  {
    /**
     * Parameters of the phase-field level (docs/model.md §3, docs/numerics.md)
     * that no other module owns: the Cahn-Hilliard model ("Phase field"), the
     * mesh
     * ("Mesh"), the time stepping ("Phase field/Time stepping"), the initial
     * state ("Initial condition") and the contact-line friction
     * ("Mechanics/Contact line mobility"). Units: µm, h, mN/m.
     */
    struct PhaseFieldParameters
    {
      // --- Phase field ---
      /** "tissue" (quartic well, A, kappa from sigma, epsilon), "tissue
       *  obstacle" (regularised double obstacle) or "double well" (A, kappa).
       */
      std::string free_energy = "tissue";
      /** Interface width epsilon [µm] (tissue free energies). */
      double interface_width = 4.0;
      /** Moreau-Yosida regularisation delta of the obstacle potential. */
      double obstacle_regularisation        = 1e-3;
      double medium_obstacle_regularisation = 0;
      /** Constant mobility M [µm^3/(h mN/m)] (tissue) or [model units]. */
      double mobility = 10.0;
      /** Add K s^2 to the mobility (tissue's Darcy flow, K from Flow). */
      bool korteweg_mobility = false;
      /** Double well height A [energy/volume] (double well free energy). */
      double well_height = 5.0;
      /** Wells c_alpha, c_beta (double well free energy). */
      double c_alpha = 0.3, c_beta = 0.7;
      /** Gradient energy coefficient kappa (double well free energy). */
      double gradient_coefficient = 2.0;
      /** Polynomial degree p of both FE_Q fields. */
      unsigned int degree = 1;
      /** "direct" (Amesos KLU), "mumps" (Amesos MUMPS, distributed) or
       *  "amg" (FGMRES with the AMG block preconditioner). */
      std::string linear_solver = "direct";
      /** GMRES preconditioned by the LU factors of an earlier Jacobian. */
      bool reuse_factorisation = true;
      /** Accept a Newton update computed with the factors in place. */
      bool simplified_newton_test = false;

      // --- Mechanics (contact-line friction) ---
      /** Contact-line mobility Gamma_w [1/(h mN/m)]; 0: static wetting. */
      double contact_line_mobility = 0.0;

      // --- Mesh ---
      /** Optional gmsh mesh file; empty: GridGenerator slab. */
      std::string mesh_file = "";
      /** Coarse cells across the gap (GridGenerator slab). */
      unsigned int coarse_cells_across_gap = 1;
      /** 3D coarse cylinder: "five-cell disk" or "cubic cells". */
      std::string cylinder_cells = "five-cell disk";
      /** Minimum refinement level (far from the interface). */
      unsigned int min_level = 2;
      /** Maximum refinement level at the interface; 0: automatic. */
      unsigned int max_level = 0;
      /** Cells wanted across 2 epsilon (automatic max level). */
      double cells_per_interface = 4.0;
      /** "shortest edge": one Max level for the whole interface, from the
       *  mesh's shortest edge; "longest edge": each interface cell by its
       *  own longest edge. */
      std::string interface_cells_by = "shortest edge";
      /** Steps between mesh adaptations; 0: never adapt. */
      unsigned int refinement_interval = 5;
      /** phi(1-phi) above which a cell is in the interface band. */
      double refinement_threshold = 0;
      /** Extra levels for interface cells near the plates (contact lines). */
      unsigned int plate_refinement_levels = 0;
      /** Nested iteration of a steady-state run: levels below Max level at
       *  which the steady state is reached first (0: off). */
      unsigned int coarse_levels_first = 0;

      // --- Time stepping ---
      /** implicit | convex splitting | bdf2 */
      std::string scheme     = "implicit";
      double      initial_dt = 1.0e-3;
      double      min_dt     = 1.0e-8;
      double      max_dt     = 1.0;
      double      tolerance  = 1.0e-3;
      /** Largest factor by which one accepted step may grow the next. */
      double max_step_growth = 2.0;
      /** false: the steps on a new mesh whose extrapolation starts from the
       *  interpolated state are accepted untested at their size. */
      bool         test_steps_after_remesh = true;
      double       newton_tolerance        = 1.0e-9;
      unsigned int max_newton              = 12;
      /** Stop when a step of Maximum time step changes phi by less than
       *  this (scaled to the wells) (0: never). */
      double steady_state_change = 0.0;
      /** Maximum number of time steps (0: unlimited). */
      unsigned int max_steps = 0;

      // --- Initial condition ---
      /** One of initial_shape_names(). */
      std::string shape = "compressed sphere";
      /** Relative amplitude a of the perturbation r = R (1 + a sin(pi z/b))
       *  of a cylinder. */
      double perturbation = 0.0;
      /** Cylinder radius [µm]; 0: sqrt(V0/(pi b)). */
      double cylinder_radius = 0.0;
      /** Initial contact angle of a sessile cap [degrees]. */
      double cap_angle = 90.0;
      /** Sessile cap: radius of the sphere of equal volume [µm]; 0: R0. */
      double cap_radius = 0.0;
      /** Mean value and amplitude of the cosine field (PFHub 1). */
      double cosine_mean = 0.5, cosine_amplitude = 0.01;

      void
      declare(dealii::ParameterHandler &prm);
    };
  } // namespace phase_field
} // namespace livebridge
