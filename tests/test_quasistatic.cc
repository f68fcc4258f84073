// The quasi-static level against the cylinder model it must reduce to at
// theta = 90°, and its rupture at the Plateau-Rayleigh limit.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/cylinder_model.h>
#include <livebridge/scene_driver.h>
#include <livebridge/young_laplace.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace livebridge;
using dealii::numbers::PI;

namespace
{
  /** Columns of a timeseries.csv by name (empty cells read as NaN). */
  std::map<std::string, std::vector<double>>
  read_csv(const std::string &path)
  {
    std::ifstream            in(path);
    std::string              line, cell;
    std::vector<std::string> names;
    std::getline(in, line);
    std::stringstream header(line);
    while (std::getline(header, cell, ','))
      names.push_back(cell);
    std::map<std::string, std::vector<double>> columns;
    while (std::getline(in, line))
      {
        std::stringstream row(line);
        for (const auto &name : names)
          {
            if (!std::getline(row, cell, ','))
              cell.clear();
            columns[name].push_back(cell.empty() ? std::nan("")
                                                 : std::stod(cell));
          }
      }
    return columns;
  }

  std::string
  scratch_directory(const std::string &name)
  {
    const auto dir = std::filesystem::current_path() / "output" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
  }
} // namespace

TEST(Quasistatic, NinetyDegreesReproducesTheCylinderModel)
{
  for (const auto &[R0, C] : {std::pair{180.0, 0.3}, std::pair{120.0, 0.25}})
    {
      SceneParameters p;
      p.geometry.aggregate_radius  = R0;
      p.geometry.compression_ratio = C;
      p.geometry.finalize("test");
      p.mechanics.contact_angle_degrees = 90;
      p.time.end_time                   = 40;
      p.output.interval                 = 2;
      const std::string   dir           = scratch_directory("qs90");
      const RunResult     r             = run_quasistatic_model(p, dir);
      const auto          ts            = read_csv(dir + "/timeseries.csv");
      const CylinderModel ode(p.biology,
                              p.geometry.plate_gap(),
                              p.geometry.initial_volume());
      ASSERT_EQ(ts.at("t_h").size(), 21u);
      for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
        {
          const double R_ode = ode.radius(ts.at("t_h")[i]);
          EXPECT_NEAR(ts.at("R1_um")[i], R_ode, 1e-6 * R_ode);
          EXPECT_NEAR(ts.at("r_contact_top_um")[i], R_ode, 1e-6 * R_ode);
        }
      EXPECT_LT(r.max_mass_balance_error, 1e-8);
      EXPECT_FALSE(r.ruptured);
    }
}

TEST(Quasistatic, SmallBridgeRupturesAtThePlateauRayleighLimit)
{
  // R0 = 80 µm, C = 0.4: b = 96 µm < b_crit, k = -3.5 µm/h. At 90° the
  // cylinder loses stability at R1 = b/pi, so the rupture time is the
  // cylinder model's with that rupture radius.
  SceneParameters p;
  p.geometry.aggregate_radius  = 80;
  p.geometry.compression_ratio = 0.4;
  p.geometry.finalize("test");
  p.mechanics.contact_angle_degrees = 90;
  p.time.end_time                   = 100;
  const std::string   dir           = scratch_directory("qs_rupture");
  const RunResult     r             = run_quasistatic_model(p, dir);
  const double        b             = p.geometry.plate_gap();
  const CylinderModel ode(p.biology, b, p.geometry.initial_volume());
  ASSERT_TRUE(r.ruptured);
  const double t_ode = ode.rupture_time(b / PI);
  EXPECT_NEAR(r.t_rupture, t_ode, 1e-6 * t_ode);
  const auto ts = read_csv(dir + "/timeseries.csv");
  EXPECT_NEAR(ts.at("R1_um").back(), b / PI, 1e-4 * b);
}

TEST(Quasistatic, WettingBridgeIsConcaveAndBalancesVolume)
{
  SceneParameters p;
  p.geometry.aggregate_radius = 180;
  p.geometry.finalize("test");
  p.mechanics.contact_angle_degrees = 60;
  p.time.end_time                   = 10;
  const std::string dir             = scratch_directory("qs60");
  const RunResult   r               = run_quasistatic_model(p, dir);
  const auto        ts              = read_csv(dir + "/timeseries.csv");
  for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
    {
      EXPECT_LT(ts.at("R2_um")[i], 0.0);                          // concave
      EXPECT_GT(ts.at("r_contact_top_um")[i], ts.at("R1_um")[i]); // foot wider
      EXPECT_NEAR(ts.at("R_neck_um")[i], ts.at("R1_um")[i], 1e-9);
    }
  EXPECT_LT(r.max_mass_balance_error, 1e-8);
}

namespace
{
  /** The number after "key": in a summary.json (NaN if null or absent). */
  double
  summary_number(const std::string &dir, const std::string &key)
  {
    std::ifstream     in(dir + "/summary.json");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s   = text.str();
    const auto        pos = s.find("\"" + key + "\":");
    if (pos == std::string::npos)
      return std::nan("");
    const std::string value = s.substr(pos + key.size() + 3);
    return value.rfind(" null", 0) == 0 ? std::nan("") : std::stod(value);
  }
} // namespace

TEST(Quasistatic, GrowthAndFilmsOffKeepTheVolume)
{
  SceneParameters p;
  p.geometry.aggregate_radius = 100;
  p.geometry.finalize("test");
  p.mechanics.contact_angle_degrees = 60;
  p.biology.growth                  = false;
  p.film.active                     = false;
  p.time.end_time                   = 50;
  p.output.interval                 = 5;
  const std::string dir             = scratch_directory("qs_closed");
  const RunResult   r               = run_quasistatic_model(p, dir);
  const auto        ts              = read_csv(dir + "/timeseries.csv");
  const double      V0              = p.geometry.initial_volume();
  ASSERT_EQ(ts.at("t_h").size(), 11u);
  EXPECT_FALSE(r.ruptured);
  for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
    {
      EXPECT_NEAR(ts.at("V_bridge_um3")[i], V0, 1e-12 * V0);
      EXPECT_NEAR(ts.at("R1_um")[i], ts.at("R1_um")[0], 1e-9);
      EXPECT_TRUE(std::isnan(ts.at("V_film_um3")[i])); // no film
      EXPECT_TRUE(std::isnan(ts.at("R_film_top_um")[i]));
    }
  // with the films (and growth) this bridge ruptures within 50 h
  SceneParameters q;
  q.geometry.aggregate_radius = 100;
  q.geometry.finalize("test");
  q.mechanics.contact_angle_degrees = 60;
  q.time.end_time                   = 50;
  EXPECT_TRUE(run_quasistatic_model(q, scratch_directory("qs_open")).ruptured);
}

TEST(Quasistatic, GrowthOrFilmsOffAtNinetyDegreesIsTheCylinderModel)
{
  // R0 = 80 µm, C = 0.4 (b = 96 µm): without growth k = -2 h v_s / b =
  // -5.83 µm/h, rupture at R1 = b/pi; without films k = alpha lambda.
  for (const bool growth : {false, true})
    {
      SceneParameters p;
      p.geometry.aggregate_radius  = 80;
      p.geometry.compression_ratio = 0.4;
      p.geometry.finalize("test");
      p.biology.growth        = growth;
      p.film.active           = !growth;
      p.time.end_time         = 30;
      p.output.interval       = 1;
      const std::string   dir = scratch_directory("qs_switches");
      const RunResult     r   = run_quasistatic_model(p, dir);
      const double        b   = p.geometry.plate_gap();
      const CylinderModel ode(
        p.biology, b, p.geometry.initial_volume(), 0.0, p.film.active);
      const auto ts = read_csv(dir + "/timeseries.csv");
      // ARKODE integrates the volume to a relative tolerance of 1e-5: R1
      // within 5e-5 µm here, where growth on or off changes k by 2.3 µm/h
      for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
        EXPECT_NEAR(ts.at("R1_um")[i],
                    ode.radius(ts.at("t_h")[i]),
                    1e-5 * ode.initial_radius());
      EXPECT_LT(r.max_mass_balance_error, 1e-8);
      if (growth)
        EXPECT_FALSE(r.ruptured);
      else
        {
          ASSERT_TRUE(r.ruptured);
          const double t_ode = ode.rupture_time(b / PI);
          EXPECT_NEAR(r.t_rupture, t_ode, 1e-6 * t_ode);
        }
    }
}

TEST(Quasistatic, EarlySpreadingPhaseAtNinetyDegreesIsTheCylinderModel)
{
  SceneParameters p;
  p.geometry.aggregate_radius  = 105;
  p.geometry.compression_ratio = 0.4;
  p.geometry.finalize("test");
  p.biology.early_phase_duration = 10;
  p.time.end_time                = 30;
  p.output.interval              = 1.5; // 10 h falls between two outputs
  const std::string   dir        = scratch_directory("qs_early");
  const RunResult     r          = run_quasistatic_model(p, dir);
  const CylinderModel ode(p.biology,
                          p.geometry.plate_gap(),
                          p.geometry.initial_volume());
  const auto          ts = read_csv(dir + "/timeseries.csv");
  ASSERT_EQ(ts.at("t_h").size(), 21u);
  for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
    {
      const double t = ts.at("t_h")[i], R_ode = ode.radius(t);
      EXPECT_NEAR(ts.at("R1_um")[i], R_ode, 1e-6 * R_ode) << "t = " << t;
      EXPECT_NEAR(ts.at("R_film_top_um")[i] - ts.at("R_film_top_um")[0],
                  14.0 * std::min(t, 10.0) + 20.0 * std::max(0.0, t - 10),
                  1e-9);
    }
  EXPECT_FALSE(r.ruptured);
}

TEST(Quasistatic, PulledCylinderTearsAtThePlateauRayleighLimit)
{
  // forced_rupture.prm at 90°: R0 = 160 µm, C = 0.1 (b = 288 µm), plates
  // pulled apart at 30 µm/h. The bridge is the cylinder of the ODE with
  // b(t) and tears when b(t) / R1(t) = pi.
  SceneParameters p;
  p.geometry.aggregate_radius       = 160;
  p.geometry.compression_ratio      = 0.1;
  p.geometry.plate_separation_speed = 30;
  p.geometry.finalize("test");
  p.time.end_time         = 20;
  p.output.interval       = 0.25;
  const std::string   dir = scratch_directory("qs_pulled");
  const RunResult     r   = run_quasistatic_model(p, dir);
  const double        b   = p.geometry.plate_gap();
  const CylinderModel ode(p.biology, b, p.geometry.initial_volume(), 30.0);
  const auto          ts = read_csv(dir + "/timeseries.csv");
  for (std::size_t i = 0; i < ts.at("t_h").size(); ++i)
    {
      const double R_ode = ode.radius(ts.at("t_h")[i]);
      EXPECT_NEAR(ts.at("R1_um")[i], R_ode, 1e-6 * R_ode);
    }
  // b(t)/R1(t) grows monotonically here: bisection for pi
  double lo = 0, hi = 20;
  ASSERT_GT(ode.plate_gap(hi) / ode.radius(hi), PI);
  while (hi - lo > 1e-10)
    {
      const double mid                                      = 0.5 * (lo + hi);
      (ode.plate_gap(mid) / ode.radius(mid) > PI ? hi : lo) = mid;
    }
  ASSERT_TRUE(r.ruptured);
  EXPECT_NEAR(r.t_rupture, hi, 1e-6 * hi);
  const double ratio = ode.plate_gap(hi) / b;
  EXPECT_NEAR(r.tearing_gap_ratio, ratio, 1e-6);
  EXPECT_NEAR(summary_number(dir, "gap_at_tearing_over_b"), ratio, 1e-6);
  EXPECT_GT(ratio, 1.3); // (pi V0)^(1/3) / b = 1.31, plus the growth
  EXPECT_LT(r.max_mass_balance_error, 1e-8);
}

TEST(Quasistatic, PulledWettingBridgeTearsAtTheStabilityLimitOfItsGap)
{
  // theta = 60°: the shapes are solved at the initial gap and scaled. At
  // tearing the volume must be the stability limit of a bridge solved at
  // the gap of that moment.
  SceneParameters p;
  p.geometry.aggregate_radius       = 120;
  p.geometry.compression_ratio      = 0.3;
  p.geometry.plate_separation_speed = 40;
  p.geometry.finalize("test");
  p.mechanics.contact_angle_degrees = 60;
  p.biology.growth                  = false;
  p.film.active                     = false;
  p.time.end_time                   = 40;
  const std::string dir             = scratch_directory("qs_pulled60");
  const RunResult   r               = run_quasistatic_model(p, dir);
  ASSERT_TRUE(r.ruptured);
  const double b_tear = p.geometry.plate_gap() + 40 * r.t_rupture;
  const double V      = p.geometry.initial_volume(); // closed: constant
  EXPECT_NEAR(summary_number(dir, "gap_at_tearing_over_b"),
              b_tear / p.geometry.plate_gap(),
              1e-9);
  const YoungLaplaceBridge at_tear(b_tear, p.mechanics.contact_angle());
  const StabilityLimit     limit =
    at_tear.stability_limit(at_tear.solve_for_volume(1.5 * V));
  EXPECT_NEAR(limit.volume, V, 1e-6 * V);
  const auto ts = read_csv(dir + "/timeseries.csv");
  EXPECT_NEAR(ts.at("R1_um").back(), limit.R1, 1e-4 * limit.R1);
  EXPECT_NEAR(ts.at("V_bridge_um3").back(), V, 1e-12 * V);
}

TEST(Quasistatic, RuptureRadiusIsTheNeckRadius)
{
  // At 90° the neck is R1: with a rupture radius above b/pi the bridge
  // ruptures when R1 reaches it, as in the ODE.
  SceneParameters p;
  p.geometry.aggregate_radius  = 80;
  p.geometry.compression_ratio = 0.4;
  p.geometry.finalize("test");
  p.model.rupture_radius = 40;
  p.time.end_time        = 40;
  const RunResult     r  = run_quasistatic_model(p, scratch_directory("qs_Rr"));
  const CylinderModel ode(p.biology,
                          p.geometry.plate_gap(),
                          p.geometry.initial_volume());
  ASSERT_TRUE(r.ruptured);
  const double t_ode = ode.rupture_time(40);
  EXPECT_NEAR(r.t_rupture, t_ode, 1e-6 * t_ode);
}

TEST(Quasistatic, CylinderInitialConditionSetsTheVolume)
{
  // prm/verification/plateau_rayleigh.prm: a cylinder of radius 50 µm, closed
  // system. Stable at b = 0.9 pi R, unstable (ruptured at once) at 1.1 pi R.
  for (const double gap : {141.37, 172.79})
    {
      SceneParameters p;
      p.geometry.aggregate_radius = 100;
      p.geometry.plate_gap_input  = gap;
      p.geometry.finalize("test");
      p.phase_field.shape           = "cylinder";
      p.phase_field.cylinder_radius = 50;
      p.biology.growth              = false;
      p.film.active                 = false;
      p.time.end_time               = 10;
      EXPECT_NEAR(initial_tissue_volume(p), PI * 50 * 50 * gap, 1e-6);
      const std::string dir = scratch_directory("qs_cylinder");
      const RunResult   r   = run_quasistatic_model(p, dir);
      const auto        ts  = read_csv(dir + "/timeseries.csv");
      EXPECT_NEAR(ts.at("R1_um")[0], 50, 1e-6);
      EXPECT_EQ(r.ruptured, gap > 50 * PI);
      if (r.ruptured)
        {
          EXPECT_EQ(r.t_rupture, 0.0);
        }
    }
}

TEST(Quasistatic, StartBelowTheFoldOfTheStableBranchRupturesAtOnce)
{
  // R0 = 180 µm at C = 0.05 (b = 342 µm) and 20°: the stable branch of this
  // gap ends at a fold at V_min = 2.76e7 µm^3 > V0 = 2.44e7 µm^3, so no
  // bridge of V0 exists and the run ruptures at t = 0 (a completed run, no
  // failure). At 30° a stable bridge exists and survives the 10 h.
  for (const double theta : {20.0, 30.0})
    {
      SceneParameters p;
      p.geometry.aggregate_radius  = 180;
      p.geometry.compression_ratio = 0.05;
      p.geometry.finalize("test");
      p.mechanics.contact_angle_degrees = theta;
      p.time.end_time                   = 10;
      const std::string dir             = scratch_directory("qs_fold_start");
      const RunResult   r               = run_quasistatic_model(p, dir);
      EXPECT_TRUE(r.failure_reason.empty()) << r.failure_reason;
      EXPECT_EQ(r.ruptured, theta < 25) << "theta = " << theta;
      if (r.ruptured)
        {
          EXPECT_EQ(r.t_rupture, 0.0);
        }
    }
}
