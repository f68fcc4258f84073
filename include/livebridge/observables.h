#pragma once

#include <livebridge/output.h>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace livebridge
{
  /** What every level reports about a finished run (summary.json). */
  struct RunResult
  {
    bool      ruptured  = false;
    double    t_rupture = std::numeric_limits<double>::quiet_NaN();
    long long steps     = 0;
    /** max over the run of |V_tissue + V_film - V_0 - int growth| / V_0 */
    double max_mass_balance_error = 0.0;
    /** max over the outputs before rupture of |V_bridge - V_tissue| /
     *  V_tissue: the tissue outside the region phi > 1/2 (phase field). */
    double max_bridge_volume_defect = 0.0;
    /** Gap at rupture over the initial gap (plates pulled apart only). */
    double tearing_gap_ratio = std::numeric_limits<double>::quiet_NaN();
    /** Why the run stopped before its end time (empty: it reached it, or
     *  stopped at rupture or at a steady state); summary.json reports it as
     *  status "failed" with this failure_reason. */
    std::string failure_reason;
    /** The signal (SIGINT, SIGTERM) that stopped the run early, 0 if none;
     *  summary.json reports it as status "interrupted". */
    int interrupt_signal = 0;
  };

  /** Least-squares slope of y(t). Needs at least two distinct t. */
  double
  fitted_slope(const std::vector<double> &t, const std::vector<double> &y);

  /**
   * k [µm/h]: slope of R1(t) over the whole run, or over its first half
   * (t <= t_rupture/2) if it ruptured. Empty with fewer than two rows.
   */
  std::optional<double>
  thinning_velocity(const std::vector<ObservableRecord> &records,
                    const RunResult                     &result);

  /**
   * R1* [µm]: R1 interpolated at @p lead hours before rupture, as the paper
   * measures it. Empty if the run did not rupture or started later.
   */
  std::optional<double>
  radius_before_rupture(const std::vector<ObservableRecord> &records,
                        const RunResult                     &result,
                        double                               lead = 2.0);

  /** Circle from an algebraic least-squares fit. */
  struct FittedCircle
  {
    double x = 0, y = 0, radius = std::numeric_limits<double>::infinity();
  };

  /**
   * Algebraic (Kåsa) least-squares circle through points (x_i, y_i):
   * minimises sum (x^2 + y^2 + D x + E y + F)^2, the paper's method for R2.
   * Returns an infinite radius for (nearly) collinear points.
   */
  FittedCircle
  fit_circle(const std::vector<std::array<double, 2>> &points);

  /**
   * Signed meridional radius R2 of a meniscus given by its (r, z) contour
   * points: > 0 convex (centre on the tissue side), < 0 concave, infinite
   * for a straight meridian. @p r_mid is the contour radius at z = 0.
   */
  double
  signed_meniscus_radius(const std::vector<std::array<double, 2>> &rz_points,
                         double                                    r_mid);
} // namespace livebridge
