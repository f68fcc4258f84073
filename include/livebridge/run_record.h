#pragma once

#include <livebridge/scene_parameters.h>

#include <string>
#include <vector>

namespace livebridge
{
  /**
   * The version of the source tree this library was built from:
   * `git describe --always --dirty`, taken at every build, or the project
   * version when the tree is not a git checkout.
   */
  std::string
  source_version();

  /**
   * Write what made a run into @p output_directory (which must exist), before
   * the run starts, so that a failed run keeps it too:
   *  - parameters.prm: every parameter as read, --set overrides included, in
   *    deal.II's parameter-file format; `livebridge parameters.prm` reruns it;
   *  - run_info.json: version (source_version()), command_line (argv as a
   *    list), parameter_file, ranks (MPI processes), start_time (ISO 8601,
   *    UTC).
   * Only MPI rank 0 writes; the other ranks return at once.
   */
  void
  write_run_record(const SceneParameters          &parameters,
                   const std::string              &output_directory,
                   const std::vector<std::string> &command_line);
} // namespace livebridge
