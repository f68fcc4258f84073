// The quasi-static level against the cylinder model it must reduce to at
// theta = 90°, and its rupture at the Plateau-Rayleigh limit.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/cylinder_model.h>
#include <livebridge/scene_driver.h>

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
