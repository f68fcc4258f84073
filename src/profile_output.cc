#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/grid/tria.h>
#include <deal.II/numerics/data_out.h>

#include <livebridge/output.h>
#include <livebridge/profile_output.h>

#include <cstdio>
#include <sstream>

namespace livebridge
{
  ProfileSeriesWriter::ProfileSeriesWriter(std::string directory)
      : directory(std::move(directory))
  {
  }

  void
  ProfileSeriesWriter::write(const double t, const BridgeProfile &profile)
  {
    using namespace dealii;
    // The meridian as a codimension-one mesh: one line cell per segment,
    // mirrored to r < 0 for the full silhouette.
    const auto               points = profile.contour();
    std::vector<Point<2>>    vertices;
    std::vector<CellData<1>> cells;
    Vector<double>           curvature;
    std::vector<double>      k;
    for (const double sign : {1.0, -1.0})
      {
        const unsigned int offset = vertices.size();
        for (const auto &p : points)
          vertices.emplace_back(sign * p[0], p[1]);
        for (unsigned int i = 0; i + 1 < points.size(); ++i)
          {
            CellData<1> cell;
            cell.vertices = {offset + i, offset + i + 1};
            cells.push_back(cell);
            // Nodes of the upper half are reversed for the lower half.
            const unsigned int n = profile.r.size() - 1;
            const unsigned int j = i < n ? n - i : i - n;
            k.push_back(profile.meridional_curvature(std::min(j, n)));
          }
      }
    Triangulation<1, 2> mesh;
    mesh.create_triangulation(vertices, cells, SubCellData());
    curvature.reinit(k.size());
    unsigned int index = 0;
    for (const auto &cell : mesh.active_cell_iterators())
      curvature[cell->active_cell_index()] = k[index++];

    DataOut<1, 2> data_out;
    data_out.attach_triangulation(mesh);
    data_out.add_data_vector(curvature, "meridional_curvature");
    data_out.build_patches();
    DataOutBase::VtkFlags flags;
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    data_out.set_flags(flags);
    char name[64];
    std::snprintf(name, sizeof(name), "profile_%05zu.vtu", entries.size());
    std::ostringstream vtu;
    data_out.write_vtu(vtu);
    write_file_atomically(directory + "/" + name, vtu.str());
    entries.emplace_back(t, name);
    write_pvd(directory + "/profile.pvd", entries);
  }
} // namespace livebridge
