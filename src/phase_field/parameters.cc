#include <livebridge/phase_field/free_energy.h>
#include <livebridge/phase_field/initial_shape.h>
#include <livebridge/phase_field/parameters.h>
#include <livebridge/phase_field/time_scheme.h>

#include <string>
#include <vector>

namespace livebridge
{
  namespace phase_field
  {
    namespace
    {
      /** "a|b|c" for a Patterns::Selection. */
      std::string
      selection(const std::vector<std::string> &names)
      {
        std::string s;
        for (const auto &name : names)
          s += (s.empty() ? "" : "|") + name;
        return s;
      }
    } // namespace

    void
    PhaseFieldParameters::declare(dealii::ParameterHandler &prm)
    {
      using namespace dealii;
      prm.enter_subsection("Phase field");
      prm.add_parameter(
        "Free energy",
        free_energy,
        "'tissue': F = int (6 sigma/eps) phi^2 (1-phi)^2 + (3 sigma eps/2) "
        "|grad phi|^2 + plate wetting energy -sigma cos(theta) phi^2 (3-2 "
        "phi), "
        "with sigma = Mechanics/Surface tension, theta = Mechanics/Contact "
        "angle, eps = 'Interface width' (1-D profile (1+tanh(x/eps))/2 of "
        "tension sigma). 'tissue obstacle': the same tension, width and "
        "wetting with the double-obstacle potential (4 sigma/(pi eps)) phi "
        "(1-phi), 0 <= phi <= 1, regularised by 'Obstacle regularisation' "
        "(profile (1+sin(x/eps))/2): a curved interface leaves almost no "
        "tissue in the medium (docs/numerics.md). 'double well': f = A "
        "(phi-c_alpha)^2 (c_beta-phi)^2, "
        "gradient coefficient kappa, no wetting energy (community benchmarks; "
        "phase-field level only, an input error at ode and quasistatic; with "
        "it Mechanics/Contact angle and Surface tension must keep their "
        "defaults and Korteweg mobility must be false).",
        Patterns::Selection(selection(free_energy_names())));
      prm.add_parameter("Interface width",
                        interface_width,
                        "[µm] eps of the tissue free energy: the interface "
                        "profile is (1+tanh(x/eps))/2. Results converge as "
                        "eps -> 0; the mesh puts 'Mesh/Cells per interface' "
                        "cells across 2 eps. Range 0.01-1e3.",
                        Patterns::Double(1e-2, 1e3));
      prm.add_parameter(
        "Obstacle regularisation",
        obstacle_regularisation,
        "[1] delta of the 'tissue obstacle' free energy: the constraint 0 <= "
        "phi <= 1 is replaced by wells of curvature (1/delta - 2) 4 "
        "sigma/(pi eps), so the bulk phases move by about delta pi eps "
        "kappa_c/4 under a surface of total curvature kappa_c (the double "
        "obstacle as delta -> 0; smaller delta, stiffer Newton systems). "
        "Range 1e-8-0.1.",
        Patterns::Double(1e-8, 0.1));
      prm.add_parameter(
        "Medium obstacle regularisation",
        medium_obstacle_regularisation,
        "[1] delta of the medium's well of the 'tissue obstacle' free "
        "energy on the cells of the far medium: cells on which, and on whose "
        "face neighbours, phi is within the band threshold (1e-3) of 0, "
        "chosen at each mesh adaptation (every 5 steps on a fixed mesh). The "
        "medium's bulk shift delta pi eps kappa_c/4 fills the whole "
        "medium, so the tissue it takes grows with the medium's volume; a "
        "small delta there keeps it out, while the interface and its foot "
        "keep 'Obstacle regularisation' (a small delta at the foot pins "
        "weakly driven contact lines; docs/numerics.md). 0: off, one delta "
        "everywhere. Needs Linear solver = direct or mumps; ignored by the "
        "other free energies. Range 0 or 1e-8-0.1.",
        Patterns::Double(0, 0.1));
      prm.add_parameter(
        "Mobility",
        mobility,
        "[µm^3/(h mN/m)] (tissue) or [length^2 / (time energy density)] "
        "(double well): constant Cahn-Hilliard mobility M in "
        "d phi/dt = div(M grad mu). Sets only the time scale of relaxation. "
        "0 (tissue only): M = K of the Flow section (R_ref^2/eta unless "
        "Flow/Permeability is set), so that shapes relax in about eta R/sigma "
        "as a viscous aggregate does. Range 0 or 1e-12-1e12.",
        Patterns::Double(0.0, 1e12));
      prm.add_parameter(
        "Korteweg mobility",
        korteweg_mobility,
        "true (tissue): add K s^2 to the mobility, s = phi clamped to [0, 1] "
        "at the old time level and K the Darcy permeability of the Flow "
        "section (derived from Mechanics/Viscosity). This is the Korteweg part "
        "of the Darcy flow u = -K (grad p - mu grad phi): its flux phi u "
        "contains -K phi^2 grad mu, integrated implicitly in mu, so shapes "
        "relax in about eta R/sigma without the time-step limit of an "
        "explicit capillary force, and the medium (s = 0) keeps only the "
        "small constant Mobility, so tissue does not dissolve into it. See "
        "docs/model.md. Tissue free energy only: an input error with 'double "
        "well'.",
        Patterns::Bool());
      prm.add_parameter("Double well height",
                        well_height,
                        "[energy/volume] A of f = A (phi-c_alpha)^2 "
                        "(c_beta-phi)^2 ('double well' only). PFHub 1: 5.",
                        Patterns::Double(1e-12, 1e12));
      prm.add_parameter("c_alpha",
                        c_alpha,
                        "[-] Lower well c_alpha ('double well' only). "
                        "PFHub 1: 0.3.",
                        Patterns::Double(-1e6, 1e6));
      prm.add_parameter("c_beta",
                        c_beta,
                        "[-] Upper well c_beta > c_alpha ('double well' "
                        "only). PFHub 1: 0.7.",
                        Patterns::Double(-1e6, 1e6));
      prm.add_parameter("Gradient coefficient",
                        gradient_coefficient,
                        "[energy/length] kappa of the gradient energy "
                        "kappa/2 |grad phi|^2 ('double well' only). "
                        "PFHub 1: 2.",
                        Patterns::Double(1e-12, 1e12));
      prm.add_parameter("Degree",
                        degree,
                        "[-] Polynomial degree p of the FE_Q elements of "
                        "both phi and mu (1-3).",
                        Patterns::Integer(1, 3));
      prm.add_parameter(
        "Linear solver",
        linear_solver,
        "Linear solver of the Newton steps: 'direct' (Trilinos Amesos KLU, "
        "gathers the matrix on rank 0; fastest for 2D, but its fill-in in "
        "3D makes one factorisation take minutes from about 1.6e4 Q1 "
        "cells) or 'mumps' (Amesos MUMPS, distributed factorisation, no "
        "row/column scaling; the direct solver for 3D) or 'amg' "
        "(GMRES, relative "
        "reduction 1e-8, with a block preconditioner of scalar Trilinos ML "
        "V-cycles on the mass and a factorised Schur complement; memory and "
        "time grow about linearly with the DoFs: for 3D and many ranks, "
        "docs/numerics.md).",
        Patterns::Selection("direct|mumps|amg"));
      prm.add_parameter(
        "Reuse factorisation",
        reuse_factorisation,
        "[-] true: keep the LU factors of an earlier Newton Jacobian (same "
        "mesh) and solve each Newton system by GMRES preconditioned with "
        "them (relative reduction 1e-10, at most 30 iterations); the matrix "
        "is refactorised when GMRES needs more than 8 iterations or fails. "
        "false: factorise every Newton matrix. Same results to the Newton "
        "tolerance; true is several times faster when the steps are small. "
        "With Scheme = ida each Jacobian IDA sets up is factorised once and "
        "its solves are direct, either way.",
        Patterns::Bool());
      prm.add_parameter(
        "Simplified Newton test",
        simplified_newton_test,
        "[-] true: from the second Newton iteration of a step on, once the "
        "last update is below 1 % of the wells' distance, the update is "
        "first computed with the LU factors already in place (one "
        "triangular solve); if it meets Newton tolerance it is applied and "
        "the step has converged without a new factorisation. The obstacle "
        "energies are piecewise quadratic, so once the active set has "
        "settled this update is at round-off and the confirming "
        "factorisation is saved (the static scenes: 17 % of the wall time, "
        "docs/speed_accuracy.md). false: every update is computed with the "
        "current Jacobian. The accepted state differs from the full Newton "
        "one by much less than the tolerance, but a different step path "
        "moves a pinch-off at the 1e-5 level. Direct solvers only (ignored "
        "with amg and ida).",
        Patterns::Bool());

      prm.enter_subsection("Time stepping");
      prm.add_parameter(
        "Scheme",
        scheme,
        "'implicit': backward Euler with f' and the wetting term at the new "
        "time (the minimising-movement step: a step is accepted only if the "
        "free energy did not increase, else dt is cut), accurate and able to "
        "jump to equilibrium with large steps. 'convex splitting': Eyre's "
        "first-order splitting (quartic and stabilised wetting implicit, "
        "concave parts explicit), unconditionally energy stable but slowed "
        "by an O(A dt) error at large steps. 'bdf2': the 'implicit' step "
        "with the second-order variable-step BDF2 formula for d phi/dt "
        "(backward Euler on the first step), its local error estimated "
        "from the quadratic extrapolation of the last three states and dt "
        "adapted as (Tolerance/error)^(1/3), step ratio at most 2; the "
        "free-energy check is kept (contact-line friction stays backward "
        "Euler). 'explicit euler': phi^{n+1} = phi^n + dt div(M grad mu^n) "
        "(mu^{n+1} from phi^{n+1}), the explicit codes' scheme, stable only "
        "below dt ~ h^4/(M kappa). 'stabilised linear': backward Euler with "
        "f'(phi^n) + S (phi^{n+1} - phi^n), S half the largest |f''| on the "
        "wells' interval (likewise the wetting term): one linear solve per "
        "step, energy stable. 'ida': SUNDIALS IDA, variable-order (1-5) BDF "
        "on the (phi, mu) DAE of 'implicit' with its own error control "
        "(relative tolerance Tolerance, absolute Tolerance x (c_beta - "
        "c_alpha) on phi) and Newton iteration; fixed meshes (Mesh/"
        "Refinement interval = 0) of closed systems with a smooth free "
        "energy only. See docs/numerics.md.",
        Patterns::Selection(selection(time_scheme_names())));
      prm.add_parameter("Initial time step",
                        initial_dt,
                        "[h] First time step (then error-controlled).",
                        Patterns::Double(1e-14, 1e6));
      prm.add_parameter("Minimum time step",
                        min_dt,
                        "[h] The run fails if a step must be cut below this "
                        "(Newton failure); a step of this size is accepted "
                        "whatever its error estimate and energy change, and "
                        "the error control never proposes less. Initial = "
                        "Minimum = Maximum time step: fixed steps. At most "
                        "Maximum time step.",
                        Patterns::Double(1e-16, 1e6));
      prm.add_parameter("Maximum time step",
                        max_dt,
                        "[h] Upper bound of the adaptive step.",
                        Patterns::Double(1e-14, 1e8));
      prm.add_parameter(
        "Maximum step growth",
        max_step_growth,
        "[-] Largest factor by which the step may grow after an accepted "
        "step (the controller's factor 0.9 (Tolerance/error)^(1/(p+1)) is "
        "capped by it). Smaller values trade a few more steps for fewer "
        "rejected ones (1.1-10).",
        Patterns::Double(1.1, 10));
      prm.add_parameter(
        "Tolerance",
        tolerance,
        "[-] Local error tolerance: a step is rejected when the estimated "
        "local error of phi, max-norm of (phi^{n+1} - linear extrapolation) "
        "times dt/(dt+dt_old) (scaled to the wells; 'bdf2': the Milne "
        "estimate from the quadratic extrapolation), exceeds it. "
        "Range 1e-8-1.",
        Patterns::Double(1e-8, 1.0));
      prm.add_parameter(
        "Test steps after remeshing",
        test_steps_after_remesh,
        "[-] false: the steps after a mesh adaptation whose extrapolation "
        "starts from the interpolated state (two steps, bdf2 three) are "
        "accepted untested and keep the controller's size, because their "
        "estimate measures the mesh transfer rather than the step. About 30 % "
        "fewer Newton iterations in bridge.prm at the same k; in the "
        "obstacle-energy small_bridge.prm it moves t_rupture by 1.7 % "
        "(docs/numerics.md). true: every step is tested.",
        Patterns::Bool());
      prm.add_parameter("Newton tolerance",
                        newton_tolerance,
                        "[-] Newton stops when its update of phi is below "
                        "this times c_beta - c_alpha in max norm. Range "
                        "1e-14-1e-3.",
                        Patterns::Double(1e-14, 1e-3));
      prm.add_parameter("Maximum Newton iterations",
                        max_newton,
                        "[-] A step whose Newton iteration has not converged "
                        "after this many iterations is retried with a "
                        "quarter of the step.",
                        Patterns::Integer(1, 100));
      prm.add_parameter(
        "Steady state change",
        steady_state_change,
        "[-] Stop before Time/End time once a step of the full 'Maximum time "
        "step' changes phi by less than this in max norm (scaled to the "
        "wells): equilibrium reached. 0 never stops early. Range 0-1.",
        Patterns::Double(0.0, 1.0));
      prm.add_parameter("Maximum steps",
                        max_steps,
                        "[-] Stop after this many accepted steps (0: no "
                        "limit).",
                        Patterns::Integer(0));
      prm.leave_subsection();
      prm.leave_subsection();

      prm.enter_subsection("Mechanics");
      prm.add_parameter(
        "Contact line mobility",
        contact_line_mobility,
        "[1/(h mN/m)] Gamma_w of the dynamic wetting condition on the plates, "
        "d phi/dt = -Gamma_w (3 sigma eps d_n phi - 6 sigma cos(theta) "
        "phi (1-phi)) (phase-field level). 0 means infinite: the static "
        "condition. Small values slow the contact line down. The reduced "
        "levels have static wetting: a value > 0 is an input error there.",
        Patterns::Double(0.0, 1e12));
      prm.leave_subsection();

      prm.enter_subsection("Mesh");
      prm.add_parameter(
        "File",
        mesh_file,
        "Coarse mesh in gmsh ASCII .msh format (quads/hexes) with boundary "
        "ids 1 = bottom plate (z = -b/2), 2 = top plate (z = +b/2), "
        "3 = outer wall, 4 = axis (or symmetry plane); a relative path is "
        "taken from the working directory, else from the parameter file's "
        "directory (the run's parameters.prm records the absolute path). "
        "[0,R]x[-b/2,b/2] (axisymmetric), [-R,R]x[-b/2,b/2] (cartesian) or "
        "the cylinder r < R, |z| < b/2 (3D), R = Geometry/Domain radius.",
        Patterns::Anything());
      prm.add_parameter("Coarse cells across gap",
                        coarse_cells_across_gap,
                        "[-] GridGenerator slab: coarse cells across the gap "
                        "(even numbers put z = 0 on a mesh line); along r "
                        "the count makes the cells about square.",
                        Patterns::Integer(1, 64));
      prm.add_parameter(
        "Cylinder cells",
        cylinder_cells,
        "3D GridGenerator cylinder r < R, |z| < b/2 (Mesh/File empty). "
        "'five-cell disk': GridGenerator's cylinder, five coarse cells per "
        "layer, their horizontal edges several times the vertical one (up to "
        "5 times at R = 250 um, b = 140 um, 2 layers), so a level that "
        "resolves the interface vertically leaves it coarse across the "
        "bridge's side. 'cubic cells': a disk refined until its edges are "
        "about h = b / Coarse cells across gap (between h/2 and 2h), extruded "
        "in that many layers: about pi R^2 / h^2 coarse cells per layer, so "
        "Min level 0 suits it (Min level >= 1 if the number of layers is "
        "odd: R1 is measured on the mesh plane z = 0).",
        Patterns::Selection("five-cell disk|cubic cells"));
      prm.add_parameter("Min level",
                        min_level,
                        "[-] Refinement level of the coarsest cells, far "
                        "from the interface (global refinements of the "
                        "coarse mesh).",
                        Patterns::Integer(0, 20));
      prm.add_parameter(
        "Max level",
        max_level,
        "[-] Refinement level of the cells at the interface. 0: the smallest "
        "level that puts 'Cells per interface' cells across 2 eps.",
        Patterns::Integer(0, 20));
      prm.add_parameter("Cells per interface",
                        cells_per_interface,
                        "[-] Cells across 2 eps wanted at the interface "
                        "(automatic Max level), counted as 'Count interface "
                        "cells along' says. 4 resolves the profile; 2-3 are "
                        "coarse variants. Range 1-100.",
                        Patterns::Double(1.0, 100.0));
      prm.add_parameter(
        "Count interface cells along",
        interface_cells_by,
        "'shortest edge': every interface cell is refined to one level, the "
        "one that puts 'Cells per interface' cells across 2 eps along the "
        "shortest cell edge of the mesh (right for the about square cells of "
        "the 2D slab). 'longest edge': each interface cell is refined until "
        "its own longest edge does, up to the level at which the mesh's "
        "longest edge would (Max level, if set, caps it instead). The 3D "
        "cylinder's cells are flat (horizontal edges 2-9 times the vertical "
        "one), so in 3D 'shortest edge' resolves the interface only "
        "vertically; 'longest edge' resolves it in every direction, at many "
        "times the cells (21 times on the static bridge's cylinder at eps = "
        "12 um, docs/speed_accuracy.md).",
        Patterns::Selection("shortest edge|longest edge"));
      prm.add_parameter("Refinement interval",
                        refinement_interval,
                        "[-] Accepted time steps between mesh adaptations "
                        "(refine at the interface, coarsen elsewhere, "
                        "transfer phi and mu); 0: keep the initial mesh.",
                        Patterns::Integer(0));
      prm.add_parameter(
        "Refinement threshold",
        refinement_threshold,
        "[-] A cell belongs to the interface band (refined to Max level) when "
        "max over its nodes of phi(1-phi) (scaled to the wells) exceeds this; "
        "other cells are coarsened to Min level. 0: the free energy's own "
        "band, 1e-2 (about +-2.3 eps) for 'tissue' and 'double well', 1e-3 "
        "for 'tissue obstacle' (its profile ends at +-pi eps/2; a coarse cell "
        "at the foot pins the contact line). It must stay above the shift of "
        "the bulk phases (eps/(12 R) for the quartic well), or the whole bulk "
        "is refined. Range 0 or 1e-12-0.25.",
        Patterns::Double(0, 0.25));
      prm.add_parameter(
        "Plate refinement levels",
        plate_refinement_levels,
        "[-] Extra refinement levels, above Max level, for the interface "
        "cells within 3 eps of a plate: the contact lines. Each level halves "
        "the cells there. The obstacle energy (tissue obstacle) at 4 cells "
        "per 2 eps holds a contact line whose drive is weak (the "
        "Plateau-Rayleigh mode of a bridge); 1 extra level frees it at a "
        "fraction of the cost of refining the whole interface "
        "(docs/numerics.md). Range 0-4.",
        Patterns::Integer(0, 4));
      prm.add_parameter(
        "Coarse levels first",
        coarse_levels_first,
        "[-] Steady-state runs (Time stepping/Steady state change > 0): "
        "reach the steady state with the interface this many levels below "
        "Max level first, then refine the interface one level and settle "
        "again from Initial time step, until Max level (nested iteration). "
        "The transient is paid on the coarse mesh; the answer is the steady "
        "state at Max level, and max_bridge_volume_defect counts the outputs "
        "from the last refinement on. A level ends at a steady step of the "
        "full Maximum time step, so Output/Interval must not be shorter. "
        "0: off. Range 0-3.",
        Patterns::Integer(0, 3));
      prm.leave_subsection();

      prm.enter_subsection("Initial condition");
      prm.add_parameter(
        "Shape",
        shape,
        "Initial phi: 'compressed sphere' (barrel of volume 4/3 pi R0^3 "
        "between the plates: a sphere of radius Rs >= R0 cut by the plates, "
        "Rs chosen so that the cut sphere keeps V0), 'cylinder' (mean radius "
        "'Cylinder radius', or from V0 if 0, optionally perturbed by "
        "'Perturbation'), 'sessile "
        "cap' (spherical cap of volume "
        "4/3 pi Rc^3, Rc = 'Cap radius', on the bottom plate with angle 'Cap "
        "angle'), 'cosine' (PFHub 1 field "
        "c0 + a (cos(0.105x)cos(0.11y) + (cos(0.13x)cos(0.087y))^2 + "
        "cos(0.025x-0.15y)cos(0.07x-0.02y)) with x, y measured from the "
        "lower left corner). The reduced levels start from the equilibrium "
        "bridge of the same volume; 'sessile cap' and 'cosine' are not "
        "bridges and an input error there.",
        Patterns::Selection(selection(initial_shape_names())));
      prm.add_parameter("Perturbation",
                        perturbation,
                        "[-] Cylinder: relative amplitude a of the radius "
                        "perturbation R(z) = R (1 + a sin(pi z/b)), the "
                        "Plateau-Rayleigh mode between plates (the mean "
                        "radius is corrected to keep V0). Compressed sphere: "
                        "the sphere's radius perturbed the same way, "
                        "Rs (1 + a sin(pi z/b)) at height z (volume kept "
                        "V0): the seed of the antisymmetric pinch-off mode, "
                        "which otherwise grows from round-off. The reduced "
                        "levels have no such mode and ignore it for the "
                        "compressed sphere. Range -0.5-0.5.",
                        Patterns::Double(-0.5, 0.5));
      prm.add_parameter("Cylinder radius",
                        cylinder_radius,
                        "[µm] Cylinder: its mean radius; 0 takes "
                        "sqrt(V0/(pi b)) from Geometry/Aggregate radius "
                        "(slender cylinders, b/R > 2.4, need this since R0 "
                        "must exceed b/2). A radius R > 0 sets the tissue "
                        "volume pi R^2 b (1 + a^2/2) at every level. Range "
                        "0-1e4.",
                        Patterns::Double(0.0, 1e4));
      prm.add_parameter("Cap angle",
                        cap_angle,
                        "[degrees] Sessile cap: contact angle of the initial "
                        "cap (its volume is 4/3 pi Rc^3, Rc = 'Cap radius'). "
                        "Range 10-170.",
                        Patterns::Double(10.0, 170.0));
      prm.add_parameter("Cap radius",
                        cap_radius,
                        "[µm] Sessile cap: its volume is 4/3 pi Rc^3 with "
                        "this Rc; 0 takes Geometry/Aggregate radius (which "
                        "must exceed b/2, so a small drop under a far plate "
                        "needs this). Range 0-1e4.",
                        Patterns::Double(0.0, 1e4));
      prm.add_parameter("Cosine mean",
                        cosine_mean,
                        "[-] c0 of the cosine field (PFHub 1: 0.5).",
                        Patterns::Double(-1e6, 1e6));
      prm.add_parameter("Cosine amplitude",
                        cosine_amplitude,
                        "[-] Amplitude of the cosine field (PFHub 1: 0.01).",
                        Patterns::Double(-1e6, 1e6));
      prm.leave_subsection();
    }
  } // namespace phase_field
} // namespace livebridge
