#pragma once

#include <livebridge/young_laplace.h>

#include <string>
#include <utility>
#include <vector>

namespace livebridge
{
  /**
   * Series of bridge meridians as VTU polylines in the (r, z) plane (both
   * sides, r and -r, so ParaView shows the silhouette) plus a .pvd record.
   */
  class ProfileSeriesWriter
  {
  public:
    /** Files go to @p directory as profile_NNNNN.vtu and profile.pvd. */
    explicit ProfileSeriesWriter(std::string directory);

    void
    write(double t, const BridgeProfile &profile);

  private:
    std::string                                 directory;
    std::vector<std::pair<double, std::string>> entries;
  };
} // namespace livebridge
