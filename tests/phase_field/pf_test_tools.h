// Shared helpers of the phase-field tests: run a verification scene with
// overrides in a scratch directory.
#pragma once

#include <livebridge/phase_field/run.h>
#include <livebridge/scene_parameters.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace pf_test
{
  inline livebridge::phase_field::Outcome
  run_scene(const std::string              &scene,
            const std::vector<std::string> &sets,
            const std::string              &tag)
  {
    livebridge::SceneParameters p;
    p.read(std::string(LIVEBRIDGE_SOURCE_DIR) + "/prm/verification/" + scene,
           sets);
    const std::string dir =
      (std::filesystem::temp_directory_path() / ("livebridge_pf_" + tag))
        .string();
    std::ostringstream log;
    return livebridge::phase_field::simulate(p, dir, log);
  }
} // namespace pf_test
