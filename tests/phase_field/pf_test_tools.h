// Shared helpers of the phase-field tests: run a verification scene with
// overrides in a folder of the build tree (ctest runs the tests there).
#pragma once

#include <livebridge/phase_field/run.h>
#include <livebridge/scene_parameters.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace pf_test
{
  /** Run prm/<path> (a scene of prm/ or prm/verification/). */
  inline livebridge::phase_field::Outcome
  run_prm(const std::string              &path,
          const std::vector<std::string> &sets,
          const std::string              &tag)
  {
    livebridge::SceneParameters p;
    p.read(std::string(LIVEBRIDGE_SOURCE_DIR) + "/prm/" + path, sets);
    const std::string dir =
      (std::filesystem::current_path() / "output" / tag).string();
    std::ostringstream log;
    return livebridge::phase_field::simulate(p, dir, log);
  }

  /** Run the verification scene prm/verification/<scene>. */
  inline livebridge::phase_field::Outcome
  run_scene(const std::string              &scene,
            const std::vector<std::string> &sets,
            const std::string              &tag)
  {
    return run_prm("verification/" + scene, sets, tag);
  }
} // namespace pf_test
