#pragma once

#include <livebridge/scene_parameters.h>

#include <string>

namespace livebridge
{
  /**
   * Check that the level can honour every physics parameter of the scene.
   * A parameter means the same at every level that can represent it (the
   * reduced levels honour growth, films, the early spreading phase, moving
   * plates and the rupture radius); a parameter that a level cannot honour,
   * set to a value other than its default, is an InputError naming the
   * parameter, its value and the level. Numerical parameters of another
   * level (mesh, time stepping, solver, film grid, nutrient and flow
   * models of the phase-field level at ode or quasistatic) are ignored by
   * design and always legal. At the phase-field level it also reads
   * Mesh/File and checks that its plates are the scene's. Writes nothing;
   * call it before any output.
   *
   * @param level ode | quasistatic | phasefield
   */
  void
  check_level(const SceneParameters &parameters, const std::string &level);

  /** The same for the scene's own Model/Level. */
  void
  check_level(const SceneParameters &parameters);

  /** Mesh/File as given if it exists from the working directory, else
   *  taken from the parameter file's directory if it exists there. */
  std::string
  resolved_mesh_file(const SceneParameters &parameters);

  /** Set Mesh/File to the absolute path of resolved_mesh_file(), so that
   *  the run's parameters.prm names the same mesh from any working
   *  directory (a resume, a rerun); left alone if empty or not found. */
  void
  make_mesh_file_absolute(SceneParameters &parameters);
} // namespace livebridge
