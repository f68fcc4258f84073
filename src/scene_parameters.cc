#include <livebridge/input_error.h>
#include <livebridge/scene_parameters.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace livebridge
{
  void
  ModelParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Model");
    prm.add_parameter(
      "Level",
      level,
      "Level of fidelity: 'ode' (the paper's cylinder model, eq. 2), "
      "'quasistatic' (volume balance + axisymmetric Young-Laplace shape with "
      "its capillary stability limit), 'phasefield' (the PDE model). Every "
      "physics parameter means the same at every level that can represent "
      "it; one that a level cannot honour, set to a value other than its "
      "default, is an input error (see the parameter). The reduced levels "
      "ignore the numerics and transport models of the phase-field level "
      "(sections Mesh, Flow, Nutrient, Phase field but its Free energy; "
      "Model/Flow, "
      "Film/Diffusivity, Mesh spacing, Plate film, Geometry/Domain radius, "
      "Dimension, Mechanics/Viscosity): they are its fast-relaxation limit, "
      "in which the shape is the capillary equilibrium at every instant.",
      Patterns::Selection("ode|quasistatic|phasefield"));
    prm.add_parameter("Rupture radius",
                      rupture_radius,
                      "[µm] The bridge ruptures when its neck (smallest "
                      "radius; R1 of the cylinder at level ode) falls to this "
                      "radius (0: at level ode when R1 vanishes). The "
                      "quasistatic level also ruptures when the shape loses "
                      "capillary stability, the phase-field level when the "
                      "neck falls below 2 eps: whichever comes first.",
                      Patterns::Double(0.0, 1.0e4));
    prm.add_parameter("Stop at rupture",
                      stop_at_rupture,
                      "Stop the run at rupture: the phase-field level stops at "
                      "the step where the rupture test fires and records it "
                      "as the last output. Reduced levels always stop "
                      "(they have no shape after rupture); the phase-field "
                      "level otherwise follows the two pieces to End time.",
                      Patterns::Bool());
    prm.add_parameter(
      "Flow",
      flow,
      "Phase-field level: 'darcy' advects the tissue with the Darcy velocity "
      "u = -K grad p, div u = Gamma - s_film (Flow section); 'none' drops u "
      "(Cahn-Hilliard with sources: growth then reaches the surface through "
      "the Cahn-Hilliard flux alone).",
      Patterns::Selection("darcy|none"));
    prm.leave_subsection();
  }

  void
  TimeParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Time");
    prm.add_parameter("End time",
                      end_time,
                      "[h] Duration of the run. Paper: experiments up to "
                      "about 100 h.",
                      Patterns::Double(0.0, 1.0e5));
    prm.leave_subsection();
  }

  SceneParameters::SceneParameters()
  {
    model.declare(prm);
    geometry.declare(prm);
    biology.declare(prm);
    mechanics.declare(prm);
    time.declare(prm);
    output.declare(prm);
    film.declare(prm);
    nutrient.declare(prm);
    flow.declare(prm);
    phase_field.declare(prm);
    geometry.finalize(source_file);
  }

  void
  SceneParameters::parse_from_string(const std::string &text,
                                     const std::string &name)
  {
    try
      {
        prm.parse_input_from_string(text, "", false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        throw InputError(name + ": " + one_line(info.str()));
      }
  }

  namespace
  {
    /**
     * Follow the include statements of a parameter file (resolved, as
     * deal.II resolves them, against the working directory) and throw an
     * InputError on a cycle or a file that cannot be opened, which deal.II
     * would otherwise follow until the stack overflows.
     */
    void
    check_includes(const std::string &file, std::vector<std::string> &chain)
    {
      namespace fs = std::filesystem;
      std::error_code error;
      const auto      canonical = fs::weakly_canonical(file, error).string();
      for (const auto &other : chain)
        if (fs::weakly_canonical(other, error).string() == canonical)
          {
            std::string cycle;
            for (const auto &f : chain)
              cycle += f + " -> ";
            throw InputError(chain.front() + ": include cycle: " + cycle +
                             file);
          }
      if (chain.size() >= 32)
        throw InputError(chain.front() + ": includes nested more than 32 deep");
      std::ifstream in(file);
      if (!fs::is_regular_file(file) || !in)
        throw InputError(chain.empty()
                           ? file + ": cannot open the parameter file"
                           : chain.back() + ": include " + file +
                               ": cannot open the file");
      chain.push_back(file);
      std::string line;
      while (std::getline(in, line))
        {
          line = line.substr(0, line.find('#'));
          std::istringstream words(line);
          std::string        keyword, name;
          words >> keyword;
          if (keyword != "include")
            continue;
          std::getline(words, name);
          name = one_line(name);
          name.erase(0, name.find_first_not_of(" \t"));
          name.erase(name.find_last_not_of(" \t") + 1);
          check_includes(name, chain);
        }
      chain.pop_back();
    }
  } // namespace

  void
  SceneParameters::read(const std::string              &prm_file,
                        const std::vector<std::string> &sets)
  {
    source_file = prm_file;
    std::ifstream in(prm_file);
    if (!std::filesystem::is_regular_file(prm_file) || !in)
      throw InputError(prm_file + ": cannot open the parameter file");
    std::vector<std::string> chain;
    check_includes(prm_file, chain);
    std::stringstream text;
    text << in.rdbuf();
    parse_from_string(text.str(), prm_file);
    for (const auto &assignment : sets)
      apply_override(assignment);
    finalize();
  }

  void
  SceneParameters::apply_override(const std::string &assignment)
  {
    const auto        equal = assignment.find('=');
    const std::string path  = one_line(assignment.substr(0, equal));
    const auto        slash = path.rfind('/');
    if (equal == std::string::npos || slash == std::string::npos ||
        slash == 0 || slash + 1 == path.size())
      throw InputError("--set '" + assignment +
                       "': expected the form \"Section/Name=value\"");
    if (assignment.find('#', equal) != std::string::npos)
      throw InputError("--set '" + assignment +
                       "': a value cannot contain '#' (it starts a comment "
                       "in a parameter file)");
    std::string       text, section;
    std::stringstream sections(path.substr(0, slash));
    unsigned int      depth = 0;
    while (std::getline(sections, section, '/'))
      {
        text += "subsection " + one_line(section) + "\n";
        ++depth;
      }
    std::string key;
    for (std::stringstream again(path.substr(0, slash));
         std::getline(again, section, '/');)
      key += one_line(section) + "/";
    overrides[key + one_line(path.substr(slash + 1))] = assignment;
    text += "set " + path.substr(slash + 1) + " = " +
            one_line(assignment.substr(equal + 1)) + "\n";
    for (unsigned int i = 0; i < depth; ++i)
      text += "end\n";
    parse_from_string(text, "--set '" + assignment + "'");
  }

  void
  SceneParameters::finalize()
  {
    geometry.finalize(origin("Geometry/Plate gap"));
  }

  std::string
  SceneParameters::origin(const std::string &parameter) const
  {
    const auto it = overrides.find(parameter);
    return it == overrides.end() ? source_file : "--set '" + it->second + "'";
  }

  void
  throw_input_error(const SceneParameters &parameters,
                    const std::string     &parameter,
                    const std::string     &value,
                    const std::string     &allowed)
  {
    throw_input_error(parameters.origin(parameter), parameter, value, allowed);
  }

  void
  SceneParameters::print(std::ostream &out) const
  {
    prm.print_parameters(out, dealii::ParameterHandler::Text);
  }
} // namespace livebridge
