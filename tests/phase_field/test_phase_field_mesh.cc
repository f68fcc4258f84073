// gmsh meshes (meshes/*.geo, meshed at build time into build/meshes): the
// physical tags become the boundary ids 1 bottom plate, 2 top plate, 3 outer
// wall, 4 axis. The axisymmetric slab is the structured 4 x 2 coarse mesh that
// GridGenerator builds for the static bridge, so a static bridge run on it
// must give the GridGenerator result to round-off; the 3D cylinder (an
// unstructured quad disk, extruded) must give the initial state of the
// GridGenerator cylinder to discretisation accuracy.
#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  const std::string mesh_dir = LIVEBRIDGE_MESH_DIR;
}

TEST(PhaseFieldMesh, GmshSlabEqualsGridGenerator)
{
  const std::vector<std::string> sets      = {"Mechanics/Contact angle=120",
                                              "Output/Interval=1e5"};
  auto                           with_file = sets;
  with_file.push_back("Mesh/File=" + mesh_dir + "/slab_axisymmetric.msh");
  const auto gg = pf_test::run_scene("static_bridge.prm", sets, "mesh_gg");
  const auto gmsh =
    pf_test::run_scene("static_bridge.prm", with_file, "mesh_gmsh");
  const auto &a = gg.final_shape, &b = gmsh.final_shape;
  ASSERT_TRUE(a.R1 && a.r_contact_top && a.r_contact_bottom && b.R1 &&
              b.r_contact_top && b.r_contact_bottom);
  std::cout << "GridGenerator: R1 " << *a.R1 << " r_c " << *a.r_contact_top
            << "/" << *a.r_contact_bottom << " cells " << gg.n_cells
            << " steps " << gg.result.steps << " | gmsh: R1 " << *b.R1
            << " r_c " << *b.r_contact_top << "/" << *b.r_contact_bottom
            << " cells " << gmsh.n_cells << " steps " << gmsh.result.steps
            << std::endl;
  EXPECT_EQ(gg.n_cells, gmsh.n_cells);
  EXPECT_NEAR(*b.R1 / *a.R1, 1.0, 1e-6);
  EXPECT_NEAR(*b.r_contact_top / *a.r_contact_top, 1.0, 1e-6);
  EXPECT_NEAR(*b.r_contact_bottom / *a.r_contact_bottom, 1.0, 1e-6);
  EXPECT_NEAR(gmsh.final_volume / gg.final_volume, 1.0, 1e-9);
  EXPECT_NEAR(gmsh.final_energy / gg.final_energy, 1.0, 1e-6);
  // the wetting condition acts on the plates (tags 1, 2): a convex bridge
  // at 120 degrees has r_contact < R1
  EXPECT_LT(*b.r_contact_top, 0.9 * *b.R1);
}

TEST(PhaseFieldMesh, GmshCylinder3D)
{
  const std::vector<std::string> sets      = {"Phase field/Interface width=16",
                                              "Mesh/Cells per interface=2",
                                              "Phase field/Linear solver=direct",
                                              "Time/End time=1e-4",
                                              "Output/Interval=1e-4"};
  auto                           with_file = sets;
  with_file.push_back("Mesh/File=" + mesh_dir + "/cylinder_3d.msh");
  const auto gg = pf_test::run_scene("bridge_3d.prm", sets, "mesh3d_gg");
  const auto gmsh =
    pf_test::run_scene("bridge_3d.prm", with_file, "mesh3d_gmsh");
  ASSERT_FALSE(gg.records.empty());
  ASSERT_FALSE(gmsh.records.empty());
  const auto &a = gg.records.front(), &b = gmsh.records.front();
  ASSERT_TRUE(a.R1_um && a.r_contact_top_um && a.r_contact_bottom_um &&
              a.V_bridge_um3 && a.n_cells && b.R1_um && b.r_contact_top_um &&
              b.r_contact_bottom_um && b.V_bridge_um3 && b.n_cells);
  std::cout << "3D t = 0, GridGenerator: R1 " << *a.R1_um << " r_c "
            << *a.r_contact_top_um << "/" << *a.r_contact_bottom_um << " V "
            << *a.V_bridge_um3 << " cells " << *a.n_cells << " | gmsh: R1 "
            << *b.R1_um << " r_c " << *b.r_contact_top_um << "/"
            << *b.r_contact_bottom_um << " V " << *b.V_bridge_um3 << " cells "
            << *b.n_cells << std::endl;
  // initial compressed sphere: R1 = Rs, r_c = sqrt(Rs^2 - b^2/4)
  const double b_gap = 140, V0 = 4.0 / 3.0 * M_PI * 1e6;
  const double Rs = std::sqrt((V0 / M_PI + b_gap * b_gap * b_gap / 12) / b_gap);
  const double rc = std::sqrt(Rs * Rs - b_gap * b_gap / 4);
  for (const auto *r : {&a, &b})
    {
      EXPECT_NEAR(*r->R1_um / Rs, 1.0, 0.01);
      EXPECT_NEAR(*r->r_contact_top_um / rc, 1.0, 0.02);
      EXPECT_NEAR(*r->r_contact_bottom_um / rc, 1.0, 0.02);
    }
  EXPECT_NEAR(*b.V_bridge_um3 / *a.V_bridge_um3, 1.0, 0.01);
}
