#include <deal.II/base/numbers.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/output.h>
#include <livebridge/phase_field/free_energy.h>
#include <livebridge/phase_field/time_scheme.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unistd.h>

namespace livebridge
{
  std::string
  resolved_mesh_file(const SceneParameters &parameters)
  {
    namespace fs         = std::filesystem;
    const auto &file     = parameters.phase_field.mesh_file;
    const auto  near_prm = fs::path(parameters.source()).parent_path() / file;
    if (file.empty() || fs::exists(file) || !fs::exists(near_prm))
      return file;
    return near_prm.string();
  }

  void
  make_mesh_file_absolute(SceneParameters &parameters)
  {
    namespace fs           = std::filesystem;
    const std::string file = resolved_mesh_file(parameters);
    if (file.empty() || !fs::is_regular_file(file))
      return;
    parameters.prm.enter_subsection("Mesh");
    parameters.prm.set("File", fs::absolute(file).lexically_normal().string());
    parameters.prm.leave_subsection();
  }

  namespace
  {
    /** Read the coarse mesh and return the extent of its last coordinate
     *  (the plates' z); an InputError if it is no mesh of this dimension. */
    template <int dim>
    std::pair<double, double>
    mesh_z_extent(const SceneParameters &parameters, const std::string &file)
    {
      dealii::Triangulation<dim> tria;
      dealii::GridIn<dim>        grid_in(tria);
      std::ifstream              in(file);
      try
        {
          grid_in.read_msh(in);
        }
      catch (const std::exception &e)
        {
          const std::string what = one_line(e.what());
          const auto        at   = what.find("Additional information:");
          throw_input_error(parameters,
                            "Mesh/File",
                            parameters.phase_field.mesh_file,
                            "not a readable gmsh mesh of quadrilaterals (2D) "
                            "or hexahedra (3D): " +
                              (at == std::string::npos
                                 ? what.substr(0, 160)
                                 : what.substr(at + 24, 160)));
        }
      double lo = std::numeric_limits<double>::max(), hi = -lo;
      for (const auto &vertex : tria.get_vertices())
        {
          lo = std::min(lo, vertex[dim - 1]);
          hi = std::max(hi, vertex[dim - 1]);
        }
      return {lo, hi};
    }

    /** Mesh/File exists, is a mesh, and its plates are the scene's. */
    void
    check_mesh_file(const SceneParameters &parameters)
    {
      const std::string file = resolved_mesh_file(parameters);
      if (file.empty())
        return;
      const auto &value = parameters.phase_field.mesh_file;
      if (!std::filesystem::exists(file))
        throw_input_error(parameters,
                          "Mesh/File",
                          value,
                          "no such file (relative paths: from the working "
                          "directory or the parameter file's directory)");
      if (!std::filesystem::is_regular_file(file))
        throw_input_error(parameters, "Mesh/File", value, "not a file");
      const auto [lo, hi] = parameters.geometry.dimension == 3
                              ? mesh_z_extent<3>(parameters, file)
                              : mesh_z_extent<2>(parameters, file);
      const double b      = parameters.geometry.plate_gap();
      if (std::abs(lo + b / 2) > 1e-6 * b || std::abs(hi - b / 2) > 1e-6 * b)
        {
          std::ostringstream why;
          why << "its plates are at z = " << lo << " and " << hi
              << " µm, the scene's at -b/2 and b/2 = +-" << b / 2
              << " µm (Geometry/Plate gap or Compression ratio)";
          throw_input_error(parameters, "Mesh/File", value, why.str());
        }
    }

    /** Parameters that are each in range but contradict one another. */
    void
    check_consistency(const SceneParameters &parameters,
                      const std::string     &level)
    {
      const double interval  = parameters.output.interval;
      const double n_outputs = parameters.time.end_time / interval;
      const double most      = level == "phasefield" ? 1e5 : 1e7;
      if (n_outputs > most)
        throw_input_error(parameters,
                          "Output/Interval",
                          format_number(interval),
                          "Time/End time / Output/Interval = " +
                            format_number(std::round(n_outputs)) +
                            " outputs, more than " + format_number(most) +
                            " at Model/Level = " + level +
                            "; raise the interval");
      if (level != "phasefield")
        return;

      const auto  &pf     = parameters.phase_field;
      const auto  &g      = parameters.geometry;
      const auto   energy = phase_field::create_free_energy(parameters);
      const double eps    = energy->interface_width();
      const double b      = g.plate_gap();
      const bool   bridge =
        pf.shape == "compressed sphere" || pf.shape == "cylinder";
      using dealii::numbers::PI;
      const double R_bridge =
        pf.shape == "cylinder" && pf.cylinder_radius > 0
          ? pf.cylinder_radius
          : std::max(g.aggregate_radius,
                     std::sqrt(g.initial_volume() / (PI * b)));
      if (bridge && pf.free_energy != "double well")
        {
          if (4 * eps > std::min(b, R_bridge))
            throw_input_error(parameters,
                              "Phase field/Interface width",
                              format_number(eps),
                              "must be below a quarter of the plate gap (" +
                                format_number(b) +
                                " µm) and of the bridge radius (" +
                                format_number(R_bridge) +
                                " µm): a wider interface is the bridge");
          if (pf.mesh_file.empty() && g.domain_radius < R_bridge + 3 * eps)
            throw_input_error(parameters,
                              "Geometry/Domain radius",
                              format_number(g.domain_radius),
                              "must exceed the initial bridge radius plus 3 "
                              "Interface width = " +
                                format_number(R_bridge + 3 * eps) + " µm");
        }

      // 3D measures R1 on the mesh plane z = 0, and only a plane that spans
      // the whole cylinder counts
      if (bridge && g.dimension == 3 && pf.mesh_file.empty() &&
          pf.min_level == 0 && pf.coarse_cells_across_gap % 2 == 1)
        throw_input_error(
          parameters,
          "Mesh/Min level",
          "0",
          "leaves no mesh plane across the whole cylinder at z = 0 with an "
          "odd Mesh/Coarse cells across gap (" +
            std::to_string(pf.coarse_cells_across_gap) +
            "), so R1 is never measured in 3D; use Min level >= 1 or an "
            "even number of coarse cells across the gap");

      // Cells at the finest level: the coarse slab refined Min level times,
      // plus a band of the finest cells about the interface.
      const unsigned int dim = g.dimension;
      const double       h0  = b / std::max(1u, pf.coarse_cells_across_gap);
      unsigned int       max_level = pf.max_level;
      if (max_level == 0)
        {
          // as the run chooses it: Cells per interface cells across 2 eps
          max_level = pf.min_level;
          for (double h = h0 / std::pow(2.0, pf.min_level);
               h > 2 * eps / pf.cells_per_interface * (1 + 1e-12) &&
               max_level < 64;
               h /= 2)
            ++max_level;
        }
      max_level = std::max(max_level, pf.min_level);
      const double width =
        (g.coordinates == "cartesian" ? 2 : 1) * g.domain_radius;
      const double coarse =
        dim == 3 ? PI * g.domain_radius * g.domain_radius * b / (h0 * h0 * h0)
                 : width * b / (h0 * h0);
      const double h = h0 / std::pow(2.0, max_level);
      const double interface =
        dim == 3 ? 2 * PI * R_bridge * (b + R_bridge) : 2 * (b + 2 * R_bridge);
      const double band =
        interface * std::max(6 * eps, 4 * h) / std::pow(h, dim - 1) / h;
      const double uniform = coarse * std::pow(2.0, dim * pf.min_level);
      const double cells =
        std::min(uniform + band, coarse * std::pow(2.0, dim * max_level));
      const double per_cell =
        (dim == 3 ? 2.0e4 : 3.0e3) * std::pow(pf.degree, dim);
      const double memory =
        static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
      if (cells * per_cell > 0.8 * memory)
        {
          std::ostringstream why;
          why << "about " << std::setprecision(2) << cells << " cells, "
              << cells * per_cell / 1e9 << " GB, more than this machine's "
              << memory / 1e9 << " GB; lower Mesh/Min level (" << pf.min_level
              << ") or Mesh/Max level (" << max_level
              << "), or raise Phase field/Interface width";
          throw_input_error(parameters,
                            uniform > band ? "Mesh/Min level"
                                           : "Mesh/Max level",
                            std::to_string(uniform > band ? pf.min_level
                                                          : max_level),
                            why.str());
        }
    }
  } // namespace

  void
  check_level(const SceneParameters &parameters, const std::string &level)
  {
    const auto &pf        = parameters.phase_field;
    const auto &mechanics = parameters.mechanics;
    const auto &geometry  = parameters.geometry;
    // the declared defaults
    const MechanicsParameters               default_mechanics;
    const phase_field::PhaseFieldParameters default_pf;

    const auto fail = [&](const std::string &parameter,
                          const std::string &value,
                          const std::string &why) {
      throw_input_error(parameters,
                        parameter,
                        value,
                        "not available at Model/Level = " + level + ": " + why);
    };

    check_consistency(parameters, level);
    if (level == "ode" || level == "quasistatic")
      {
        if (level == "ode" && mechanics.contact_angle_degrees !=
                                default_mechanics.contact_angle_degrees)
          fail("Mechanics/Contact angle",
               format_number(mechanics.contact_angle_degrees),
               "the cylinder model is a straight cylinder (90 degrees); "
               "other angles need quasistatic or phasefield");
        if (geometry.dimension == 2 && geometry.coordinates == "cartesian")
          fail("Geometry/Coordinates",
               geometry.coordinates,
               "a planar bridge (Dimension = 2); the reduced levels solve "
               "the axisymmetric bridge");
        if (pf.free_energy == "double well")
          fail("Phase field/Free energy",
               pf.free_energy,
               "a phase-field free energy without tissue tension or "
               "wetting; the reduced levels solve the tissue bridge");
        if (pf.shape == "sessile cap" || pf.shape == "cosine")
          fail("Initial condition/Shape",
               pf.shape,
               "not a bridge between the plates; the reduced levels start "
               "from the bridge of the initial volume (compressed sphere or "
               "cylinder)");
        if (pf.contact_line_mobility != default_pf.contact_line_mobility)
          fail("Mechanics/Contact line mobility",
               format_number(pf.contact_line_mobility),
               "the reduced levels have static wetting, the Young angle at "
               "every instant (Contact line mobility = 0)");
      }
    else if (level == "phasefield")
      {
        check_mesh_file(parameters);
        if (pf.min_dt > pf.max_dt)
          throw_input_error(parameters,
                            "Phase field/Time stepping/Minimum time step",
                            format_number(pf.min_dt),
                            "must not exceed Maximum time step (" +
                              format_number(pf.max_dt) + ")");
        if (pf.medium_obstacle_regularisation != 0)
          {
            const std::string value =
              format_number(pf.medium_obstacle_regularisation);
            const std::string name =
              "Phase field/Medium obstacle regularisation";
            if (pf.medium_obstacle_regularisation < 1e-8)
              throw_input_error(parameters,
                                name,
                                value,
                                "must be 0 (off) or in 1e-8-0.1");
            if (pf.free_energy == "tissue obstacle" &&
                pf.linear_solver == "amg")
              throw_input_error(parameters,
                                name,
                                value,
                                "needs Phase field/Linear solver = direct or "
                                "mumps (the amg block preconditioner knows "
                                "one medium well)");
          }
        if (pf.free_energy == "double well")
          {
            if (pf.korteweg_mobility)
              fail("Phase field/Korteweg mobility",
                   "true",
                   "it adds the tissue's Darcy permeability to the "
                   "mobility and needs Phase field/Free energy = tissue, "
                   "not double well");
            if (pf.mobility == 0)
              throw_input_error(parameters,
                                "Phase field/Mobility",
                                "0",
                                "must be > 0 with Free energy = double well "
                                "(0 derives it from the tissue viscosity)");
            if (mechanics.contact_angle_degrees !=
                default_mechanics.contact_angle_degrees)
              fail("Mechanics/Contact angle",
                   format_number(mechanics.contact_angle_degrees),
                   "Phase field/Free energy = double well has no wetting "
                   "energy (its contact angle is 90 degrees); use tissue");
            if (mechanics.surface_tension != default_mechanics.surface_tension)
              fail("Mechanics/Surface tension",
                   format_number(mechanics.surface_tension),
                   "with Phase field/Free energy = double well the tension "
                   "follows from Double well height and Gradient "
                   "coefficient; use tissue");
          }
        if (geometry.plate_separation_speed > 0 &&
            !phase_field::create_time_scheme(pf.scheme)
               ->supports_moving_plates())
          throw_input_error(parameters,
                            "Phase field/Time stepping/Scheme",
                            pf.scheme,
                            "moving plates (Geometry/Plate separation speed > "
                            "0) need Scheme = implicit, convex splitting or "
                            "stabilised linear (the ALE mass term is first "
                            "order)");
        if (pf.scheme == "ida")
          {
            const auto ida_needs = [&](const std::string &what) {
              throw_input_error(parameters,
                                "Phase field/Time stepping/Scheme",
                                pf.scheme,
                                "SUNDIALS IDA integrates a fixed mesh of a "
                                "closed system with a smooth free energy: " +
                                  what);
            };
            if (pf.free_energy == "tissue obstacle")
              ida_needs("not with Free energy = tissue obstacle (a "
                        "variational inequality); use double well or tissue");
            if (pf.refinement_interval > 0)
              ida_needs("set Mesh/Refinement interval = 0");
            if (parameters.biology.growth)
              ida_needs("set Biology/Growth = false");
            if (parameters.film.active)
              ida_needs("set Film/Active = false");
            if (parameters.model.flow == "darcy" && parameters.flow.korteweg)
              ida_needs("not with the Korteweg-driven Darcy flow (Model/Flow "
                        "= darcy with Flow/Korteweg = true)");
          }
        if (pf.coarse_levels_first > 0)
          {
            const std::string name  = "Mesh/Coarse levels first";
            const std::string value = std::to_string(pf.coarse_levels_first);
            if (!(pf.steady_state_change > 0))
              throw_input_error(parameters,
                                name,
                                value,
                                "needs a steady-state run (Phase field/Time "
                                "stepping/Steady state change > 0)");
            if (pf.scheme == "ida")
              throw_input_error(parameters,
                                name,
                                value,
                                "not with Scheme = ida (a fixed mesh)");
            if (pf.refinement_interval == 0)
              throw_input_error(parameters,
                                name,
                                value,
                                "needs an adaptive mesh (Mesh/Refinement "
                                "interval > 0)");
            // each level ends at a steady step of the full Maximum time
            // step; outputs closer than that cut every step short, and the
            // run would stay on the coarse levels to the end
            if (parameters.output.interval < pf.max_dt * (1 - 1e-12))
              throw_input_error(
                parameters,
                name,
                value,
                "needs Output/Interval >= Phase field/Time stepping/Maximum "
                "time step (" +
                  format_number(pf.max_dt) +
                  " h): the steady-state test that moves to the next level "
                  "needs a full maximum step, which outputs every " +
                  format_number(parameters.output.interval) + " h cut short");
          }
        if (pf.scheme == "stabilised linear" &&
            pf.free_energy == "tissue obstacle")
          throw_input_error(parameters,
                            "Phase field/Time stepping/Scheme",
                            pf.scheme,
                            "not with Free energy = tissue obstacle: its "
                            "stiff wells outside [0, 1] would need a "
                            "stabiliser of their curvature; use implicit, "
                            "convex splitting or bdf2");
      }
  }

  void
  check_level(const SceneParameters &parameters)
  {
    check_level(parameters, parameters.model.level);
  }
} // namespace livebridge
