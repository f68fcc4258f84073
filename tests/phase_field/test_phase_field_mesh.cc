// gmsh meshes (meshes/*.geo, meshed at build time into build/meshes): the
// physical tags become the boundary ids 1 bottom plate, 2 top plate, 3 outer
// wall, 4 axis. The axisymmetric slab is the structured 4 x 2 coarse mesh that
// GridGenerator builds for the static bridge, so a static bridge run on it
// must give the GridGenerator result to round-off; the 3D cylinder (an
// unstructured quad disk, extruded) must give the initial state of the
// GridGenerator cylinder to discretisation accuracy.
#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>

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

namespace
{
  /** A ball of radius R about the origin with the quartic's profile. */
  template <int dim>
  class Ball : public dealii::Function<dim>
  {
  public:
    Ball(const double R, const double eps)
        : R(R)
        , eps(eps)
    {
    }
    double
    value(const dealii::Point<dim> &p, unsigned int = 0) const override
    {
      return 0.5 * (1 - std::tanh((p.norm() - R) / eps));
    }

  private:
    const double R, eps;
  };
} // namespace

TEST(PhaseFieldMesh, PlateRefinementRefinesOnlyTheContactLines)
{
  // a ball of radius 100 um cut by the plates at z = +-70 um (the interface
  // meets them at r = 71.4 um): with one plate level the band cells within
  // 3 eps of a plate are one level finer than the band elsewhere
  livebridge::SceneParameters p;
  p.read(std::string(LIVEBRIDGE_SOURCE_DIR) +
           "/prm/verification/static_bridge.prm",
         {"Mesh/Plate refinement levels=1"});
  auto s      = livebridge::phase_field::make_settings(p);
  s.min_level = 2;
  s.max_level = 5;
  livebridge::phase_field::CahnHilliard<2> ch(MPI_COMM_WORLD, s);
  ch.make_mesh();
  const double eps = s.energy->interface_width(), b = s.plate_gap;
  ASSERT_EQ(s.plate_refinement_levels, 1u);
  EXPECT_NEAR(s.plate_refinement_distance, 3 * eps, 1e-12);
  ch.set_initial_condition(Ball<2>(100, eps));
  unsigned int finest_at_plates = 0, finest_elsewhere = 0, n_finest = 0;
  for (const auto &cell : ch.get_triangulation().active_cell_iterators())
    if (cell->is_locally_owned())
      {
        double wall_distance = b;
        for (const unsigned int v : cell->vertex_indices())
          wall_distance =
            std::min(wall_distance, 0.5 * b - std::abs(cell->vertex(v)[1]));
        const unsigned int level = cell->level();
        if (wall_distance < 3 * eps)
          finest_at_plates = std::max(finest_at_plates, level);
        else if (wall_distance > 6 * eps)
          finest_elsewhere = std::max(finest_elsewhere, level);
        if (level == s.max_level + 1)
          {
            ++n_finest;
            // only at the contact lines: in the band (phi (1 - phi) > 1e-3,
            // within 3.5 eps of |p| = 100) and near a plate (its parent had
            // a vertex within 3 eps of one)
            EXPECT_LT(std::abs(cell->center().norm() - 100),
                      3.5 * eps + 2 * cell->diameter());
            EXPECT_LT(wall_distance,
                      3 * eps + 2 * cell->extent_in_direction(1));
          }
      }
  finest_at_plates =
    dealii::Utilities::MPI::max(finest_at_plates, MPI_COMM_WORLD);
  finest_elsewhere =
    dealii::Utilities::MPI::max(finest_elsewhere, MPI_COMM_WORLD);
  n_finest = dealii::Utilities::MPI::sum(n_finest, MPI_COMM_WORLD);
  EXPECT_EQ(finest_at_plates, s.max_level + 1);
  EXPECT_EQ(finest_elsewhere, s.max_level);
  EXPECT_GT(n_finest, 0u);
}

namespace
{
  /** The longest edges of the cells that phi = 1/2 crosses: (largest,
   *  number above @p size). */
  std::pair<double, unsigned int>
  interface_cell_edges(const livebridge::phase_field::CahnHilliard<3> &ch,
                       const double                                    R,
                       const double                                    size)
  {
    double       largest = 0;
    unsigned int above   = 0;
    for (const auto &cell : ch.get_triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          double inner = 1e300, outer = 0, longest = 0;
          for (const unsigned int v : cell->vertex_indices())
            {
              inner = std::min(inner, cell->vertex(v).norm());
              outer = std::max(outer, cell->vertex(v).norm());
            }
          if (!(inner < R && outer > R))
            continue;
          for (const unsigned int l : cell->line_indices())
            longest = std::max(longest, cell->line(l)->diameter());
          largest = std::max(largest, longest);
          above += longest > size * (1 + 1e-9);
        }
    return {dealii::Utilities::MPI::max(largest, MPI_COMM_WORLD),
            dealii::Utilities::MPI::sum(above, MPI_COMM_WORLD)};
  }
} // namespace

TEST(PhaseFieldMesh, LongestEdgeResolvesTheInterfaceOfTheFlat3DCells)
{
  // the 3D cylinder of the static bridge (radius 250 um, gap 140 um, two
  // coarse layers, a ball of radius 100 um): its cells are flat, so refining
  // the interface to the level whose shortest (vertical) edge holds 2 cells per
  // 2 eps leaves cells across the ball's side that are wider than that;
  // counting along each cell's longest edge refines those further, and no
  // further than they need
  const double eps = 12, size = 12; // 2 cells per 2 eps
  const double R     = 100;
  const auto   build = [&](const std::string &count) {
    livebridge::SceneParameters p;
    p.read(std::string(LIVEBRIDGE_SOURCE_DIR) +
             "/prm/verification/static_bridge.prm",
           {"Geometry/Dimension=3",
            "Mesh/Min level=1",
            "Mesh/Cells per interface=2",
            "Phase field/Interface width=12",
            "Mesh/Count interface cells along=" + count});
    auto s = livebridge::phase_field::make_settings(p);
    EXPECT_NEAR(s.energy->interface_width(), eps, 1e-12);
    EXPECT_NEAR(s.interface_cell_size,
                count == "longest edge" ? size : 0,
                1e-12);
    return s;
  };
  // shortest edge: the level whose vertical edge (70 um / 2^l) is <= 12 um
  auto flat      = build("shortest edge");
  flat.max_level = 3; // 8.75 um vertically
  livebridge::phase_field::CahnHilliard<3> by_level(MPI_COMM_WORLD, flat);
  by_level.make_mesh();
  EXPECT_NEAR(by_level.min_cell_size(), 35, 1e-9); // level 1, vertical
  by_level.set_initial_condition(Ball<3>(R, eps));
  const auto [flat_largest, flat_above] =
    interface_cell_edges(by_level, R, size);
  std::cout << "shortest edge: cells " << by_level.n_cells()
            << ", longest interface edge " << flat_largest << " um, "
            << flat_above << " interface cells wider than " << size << " um"
            << std::endl;
  EXPECT_GT(flat_largest, 1.4 * size);
  EXPECT_GT(flat_above, 0u);

  // longest edge, capped at 6 levels: every interface cell fits
  auto per_cell      = build("longest edge");
  per_cell.max_level = 6;
  livebridge::phase_field::CahnHilliard<3> by_edge(MPI_COMM_WORLD, per_cell);
  by_edge.make_mesh();
  by_edge.set_initial_condition(Ball<3>(R, eps));
  const auto [largest, above] = interface_cell_edges(by_edge, R, size);
  std::cout << "longest edge: cells " << by_edge.n_cells()
            << ", longest interface edge " << largest << " um" << std::endl;
  EXPECT_EQ(above, 0u);
  EXPECT_LE(largest, size * (1 + 1e-9));
  // and no finer than needed: some interface cell is wider than size / 2
  EXPECT_GT(largest, 0.5 * size);
  EXPECT_GT(by_edge.n_cells(), by_level.n_cells());
}
