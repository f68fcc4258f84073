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

#include <algorithm>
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
  // GridGenerator's five-cell disk, the mesh of cylinder_3d.msh
  const std::vector<std::string> sets      = {"Phase field/Interface width=16",
                                              "Phase field/Free energy=tissue",
                                              "Mesh/Cylinder cells=five-cell disk",
                                              "Mesh/Min level=1",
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
  const auto   build = [&](const std::string &count,
                         const std::string &cells = "five-cell disk") {
    livebridge::SceneParameters p;
    p.read(std::string(LIVEBRIDGE_SOURCE_DIR) +
             "/prm/verification/static_bridge.prm",
           {"Geometry/Dimension=3",
            "Mesh/Min level=" + std::string(cells == "cubic cells" ? "0" : "1"),
            "Mesh/Cells per interface=2",
            "Phase field/Interface width=12",
            "Mesh/Count interface cells along=" + count,
            "Mesh/Cylinder cells=" + cells});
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

  // the about cubic coarse cells need only a fraction of those cells for
  // the same resolution
  auto cubic      = build("longest edge", "cubic cells");
  cubic.max_level = 6;
  livebridge::phase_field::CahnHilliard<3> by_cube(MPI_COMM_WORLD, cubic);
  by_cube.make_mesh();
  by_cube.set_initial_condition(Ball<3>(R, eps));
  const auto [cube_largest, cube_above] =
    interface_cell_edges(by_cube, R, size);
  std::cout << "longest edge, cubic cells: cells " << by_cube.n_cells()
            << ", longest interface edge " << cube_largest << " um"
            << std::endl;
  EXPECT_EQ(cube_above, 0u);
  EXPECT_GT(cube_largest, 0.5 * size);
  EXPECT_LT(by_cube.n_cells(), by_edge.n_cells() / 2);
}

namespace
{
  /** Longest over shortest edge of a cell. */
  template <typename Cell>
  double
  aspect_ratio(const Cell &cell)
  {
    double lo = 1e300, hi = 0;
    for (const unsigned int l : cell->line_indices())
      {
        lo = std::min(lo, cell->line(l)->diameter());
        hi = std::max(hi, cell->line(l)->diameter());
      }
    return hi / lo;
  }
} // namespace

TEST(PhaseFieldMesh, CubicCellCylinderIsTheCylinderInAboutCubicCells)
{
  // the static bridge's cylinder in 3D (R = 250 um, b = 140 um, two coarse
  // layers of 70 um): every coarse cell of the extruded disk has edges within
  // a factor 2 of each other, while GridGenerator's five-cell cylinder is
  // flat; plates, wall and volume are those of the cylinder
  const auto settings = [](const std::string &cells) {
    livebridge::SceneParameters p;
    p.read(std::string(LIVEBRIDGE_SOURCE_DIR) +
             "/prm/verification/static_bridge.prm",
           {"Geometry/Dimension=3",
            "Mesh/Min level=0",
            "Phase field/Interface width=12",
            "Mesh/Cells per interface=2",
            "Mesh/Cylinder cells=" + cells});
    return livebridge::phase_field::make_settings(p);
  };
  const double R = 250, b = 140;
  const auto   cubic = settings("cubic cells");
  EXPECT_TRUE(cubic.cubic_cylinder_cells);
  EXPECT_FALSE(settings("five-cell disk").cubic_cylinder_cells);

  livebridge::phase_field::CahnHilliard<3> five(MPI_COMM_WORLD,
                                                settings("five-cell disk"));
  five.make_mesh();
  double five_worst = 0;
  for (const auto &cell : five.get_triangulation().active_cell_iterators())
    five_worst = std::max(five_worst, aspect_ratio(cell));
  EXPECT_GT(five_worst, 3.0);

  livebridge::phase_field::CahnHilliard<3> ch(MPI_COMM_WORLD, cubic);
  ch.make_mesh();
  namespace boundary = livebridge::phase_field::boundary;
  double       worst = 0, volume = 0;
  unsigned int bottom = 0, top = 0, wall = 0;
  for (const auto &cell : ch.get_triangulation().active_cell_iterators())
    {
      worst = std::max(worst, aspect_ratio(cell));
      volume += cell->measure();
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const auto   c = face->center();
            const double r = std::hypot(c[0], c[1]);
            switch (face->boundary_id())
              {
                case boundary::bottom_plate:
                  ++bottom;
                  EXPECT_NEAR(c[2], -b / 2, 1e-9);
                  break;
                case boundary::top_plate:
                  ++top;
                  EXPECT_NEAR(c[2], b / 2, 1e-9);
                  break;
                case boundary::outer_wall:
                  ++wall;
                  for (const unsigned int v : face->vertex_indices())
                    EXPECT_NEAR(std::hypot(face->vertex(v)[0],
                                           face->vertex(v)[1]),
                                R,
                                1e-9 * R);
                  EXPECT_GT(r, 0.95 * R);
                  break;
                default:
                  ADD_FAILURE() << "boundary id " << face->boundary_id();
              }
          }
    }
  std::cout << "cubic cells: " << ch.n_cells() << " coarse cells, aspect "
            << worst << " (five-cell disk " << five_worst << "), volume "
            << volume / (M_PI * R * R * b) << " of pi R^2 b" << std::endl;
  EXPECT_LE(worst, 2.0 + 1e-9);
  EXPECT_GT(bottom, 0u);
  EXPECT_EQ(bottom, top);
  EXPECT_GT(wall, 0u);
  // the coarse cells are straight-sided: the volume is that of the prism
  // on the regular polygon of the disk's boundary edges (two layers, so two
  // wall faces per edge), which is within 3 % of the cylinder's
  const double n = wall / 2.0;
  EXPECT_NEAR(volume / (0.5 * n * R * R * std::sin(2 * M_PI / n) * b),
              1.0,
              1e-12);
  EXPECT_NEAR(volume / (M_PI * R * R * b), 1.0, 0.03);
}

namespace
{
  /** phi falling linearly through 1/2 on the surface r = R + slope z over
   *  a band of 6 eps, 1 inside and 0 outside it. */
  class LinearProfile : public dealii::Function<2>
  {
  public:
    LinearProfile(const double R, const double slope, const double eps)
        : R(R)
        , slope(slope)
        , eps(eps)
    {
    }
    double
    value(const dealii::Point<2> &p, unsigned int = 0) const override
    {
      const double d = p[0] - (R + slope * p[1]);
      return std::clamp(0.5 - d / (6 * eps), 0.0, 1.0);
    }

  private:
    const double R, slope, eps;
  };
} // namespace

TEST(PhaseFieldMesh, TissueRegionVolumeIsExactOnAnyCut)
{
  // The volume of {phi > 1/2} of a field that is linear across its
  // interface is the frustum r < R + slope z between the plates, whether
  // the surface runs along mesh lines, between them or across them. The
  // field is interpolated exactly by Q1 and Q2, so the measure must be
  // exact to round-off. A sub-cell sampling of phi would miss by up to half
  // a sub-cell times the surface.
  livebridge::SceneParameters p;
  p.read(std::string(LIVEBRIDGE_SOURCE_DIR) +
           "/prm/verification/static_bridge.prm",
         {});
  for (const unsigned int degree : {1u, 2u})
    {
      auto s = livebridge::phase_field::make_settings(p);
      // the band (6 eps = 24 µm) refined to cells of about 1 µm
      s.degree    = degree;
      s.min_level = 2;
      s.max_level = 6;
      livebridge::phase_field::CahnHilliard<2> ch(MPI_COMM_WORLD, s);
      ch.make_mesh();
      const double eps = s.energy->interface_width(), b = s.plate_gap;
      // 80 µm is a coarse mesh line; the others cut cells at 0.3 and 0.01 of
      // their width or cross them obliquely
      for (const auto &[R, slope] : std::vector<std::pair<double, double>>{
             {80.0, 0.0}, {80.3, 0.0}, {80.01, 0.0}, {81.7, 0.2}})
        {
          ch.set_initial_condition(LinearProfile(R, slope, eps));
          const double exact =
            M_PI * b * (R * R + slope * slope * b * b / 12.0);
          const double V = ch.tissue_region_volume();
          std::cout << "Q" << degree << ", r = " << R << " + " << slope
                    << " z: V / V_exact - 1 = " << V / exact - 1 << std::endl;
          EXPECT_NEAR(V / exact, 1.0, 1e-10)
            << "Q" << degree << ", R = " << R << ", slope = " << slope;
        }
    }
}
