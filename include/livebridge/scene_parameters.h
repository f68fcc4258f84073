#pragma once

#include <deal.II/base/parameter_handler.h>

#include <livebridge/biology.h>
#include <livebridge/darcy.h>
#include <livebridge/film.h>
#include <livebridge/geometry.h>
#include <livebridge/mechanics.h>
#include <livebridge/nutrient.h>
#include <livebridge/output.h>
#include <livebridge/phase_field/parameters.h>

#include <map>
#include <string>
#include <vector>

namespace livebridge
{
  /** Which level of fidelity solves the scene (docs/model.md §1.2). */
  struct ModelParameters
  {
    /** ode | quasistatic | phasefield */
    std::string level = "ode";
    /** R1 below which the reduced models declare rupture [µm]. */
    double rupture_radius = 0.0;
    /** Stop the run at rupture instead of following the pieces. */
    bool stop_at_rupture = false;
    /** Tissue flow of the phase-field level: darcy | none. */
    std::string flow = "darcy";

    void
    declare(dealii::ParameterHandler &prm);
  };

  /** Time interval of a run. */
  struct TimeParameters
  {
    /** End time [h]. */
    double end_time = 100.0;

    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * Every parameter of a scene. Each module declares its own subsection
   * next to the code that uses it; this class only gathers them, reads a
   * prm file plus --set overrides, and checks them. Bad input throws
   * InputError before anything is written.
   */
  class SceneParameters
  {
  public:
    SceneParameters();

    // The ParameterHandler binds to the members below: no copies.
    SceneParameters(const SceneParameters &) = delete;
    SceneParameters &
    operator=(const SceneParameters &) = delete;

    /**
     * Read @p prm_file, then apply overrides of the form
     * "Section/Name=value" (nested sections separated by '/').
     */
    void
    read(const std::string &prm_file, const std::vector<std::string> &sets);

    /** Print every parameter with its documentation. */
    void
    print(std::ostream &out) const;

    /** Name of the file the parameters were read from. */
    const std::string &
    source() const
    {
      return source_file;
    }

    /** Where a parameter ("Section/Name") got its value: the --set that
     *  overrode it ("--set 'Section/Name=value'") or the parameter file. */
    std::string
    origin(const std::string &parameter) const;

    ModelParameters     model;
    GeometryParameters  geometry;
    BiologyParameters   biology;
    MechanicsParameters mechanics;
    TimeParameters      time;
    OutputParameters    output;
    FilmParameters      film;
    NutrientParameters  nutrient;
    DarcyParameters     flow;
    /** Phase-field level: Phase field, Mesh, Initial condition sections. */
    phase_field::PhaseFieldParameters phase_field;

    /** The underlying handler; extra modules declare their sections here. */
    dealii::ParameterHandler prm;

  private:
    void
    apply_override(const std::string &assignment);
    void
    parse_from_string(const std::string &text, const std::string &name);
    void
    finalize();

    std::string source_file = "<defaults>";
    /** "Section/Name" -> the last --set assignment of it */
    std::map<std::string, std::string> overrides;
  };

  /** An InputError naming the parameter, its value, what is allowed, and
   *  where the value came from (the parameter file or a --set). */
  [[noreturn]] void
  throw_input_error(const SceneParameters &parameters,
                    const std::string     &parameter,
                    const std::string     &value,
                    const std::string     &allowed);
} // namespace livebridge
