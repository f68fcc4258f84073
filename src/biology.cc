#include <livebridge/biology.h>

#include <algorithm>

namespace livebridge
{
  void
  BiologyParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Biology");
    prm.add_parameter("Doubling time",
                      doubling_time,
                      "[h] Cell doubling time t_d; the growth rate is "
                      "alpha = 1/t_d. Paper: 18 h (16-30 h).",
                      Patterns::Double(0.1, 1.0e4));
    prm.add_parameter("Proliferation depth",
                      proliferation_depth,
                      "[µm] Depth lambda of the nutrient-rich rim in which "
                      "cells divide. Paper: 3 x 2 R_cell = 42 µm.",
                      Patterns::Double(0.1, 1.0e4));
    prm.add_parameter("Film thickness",
                      film_thickness,
                      "[µm] Thickness h of the spreading monolayer (one cell "
                      "layer). Paper: 14 µm.",
                      Patterns::Double(0.0, 1.0e3));
    prm.add_parameter("Spreading velocity",
                      spreading_velocity,
                      "[µm/h] Speed v_s of the film front on each plate (after "
                      "the early phase). Paper: 20 µm/h.",
                      Patterns::Double(0.0, 1.0e3));
    prm.add_parameter("Early spreading velocity",
                      early_spreading_velocity,
                      "[µm/h] Film speed during the early phase. Paper: 14 "
                      "µm/h for the first 10 h.",
                      Patterns::Double(0.0, 1.0e3));
    prm.add_parameter("Early phase duration",
                      early_phase_duration,
                      "[h] Duration of the early spreading phase (film speed "
                      "Early spreading velocity, at every level); 0 switches "
                      "it off, so that v_s is constant as in the paper's eq. "
                      "(2). Paper: 10 h.",
                      Patterns::Double(0.0, 1.0e4));
    prm.add_parameter("Growth",
                      growth,
                      "Switch cell growth on or off, at every level (false: "
                      "no growth term; the cylinder model's k is then "
                      "-2 h v_s / b).",
                      Patterns::Bool());
    prm.leave_subsection();
  }

  double
  BiologyParameters::spreading_distance(const double t) const
  {
    const double t_early = std::min(t, early_phase_duration);
    return early_spreading_velocity * t_early +
           spreading_velocity * std::max(0.0, t - early_phase_duration);
  }
} // namespace livebridge
