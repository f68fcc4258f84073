#include <livebridge/output.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace livebridge
{
  void
  OutputParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii;
    prm.enter_subsection("Output");
    prm.add_parameter("Directory",
                      directory,
                      "Directory for timeseries.csv, summary.json and the "
                      "shape files. Empty: output/<prm file name without "
                      ".prm>. The command line option --output overrides it.",
                      Patterns::Anything());
    prm.add_parameter("Interval",
                      interval,
                      "[h] Time between output steps (rows of timeseries.csv "
                      "and shape snapshots).",
                      Patterns::Double(1.0e-6, 1.0e5));
    prm.add_parameter(
      "Format",
      format,
      "Solution files of a phase-field run: 'vtu' (solution_NNNN.pvtu with "
      "one .vtu per rank, listed in solution.pvd) or 'hdf5' (one "
      "solution_NNNN.h5 per output for all ranks, written by parallel HDF5, "
      "listed in solution.xdmf, which ParaView and VisIt open; for large "
      "runs).",
      Patterns::Selection("vtu|hdf5"));
    prm.add_parameter(
      "Checkpoint interval",
      checkpoint_interval,
      "[min] Wall-clock time between checkpoints of a phase-field run "
      "(OUTPUT_DIR/checkpoint/, two slots: a kill while one is written "
      "leaves the other); livebridge --resume OUTPUT_DIR continues from the "
      "newest. Also written on SIGINT/SIGTERM and, unless 0, at the end "
      "(--resume --set 'Time/End time=T' extends a finished run). 0: only "
      "on a signal. The reduced levels keep no checkpoints: a resume reruns "
      "them (a second).",
      Patterns::Double(0.0, 1.0e6));
    prm.leave_subsection();
  }

  void
  write_file_atomically(const std::string &path, const std::string &contents)
  {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path tmp =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp" + std::to_string(getpid()));
    {
      std::ofstream out(tmp, std::ios::binary);
      if (!out)
        throw std::runtime_error("cannot write " + tmp.string());
      out << contents;
      out.flush();
      if (!out)
        throw std::runtime_error("failed writing " + tmp.string());
    }
    fs::rename(tmp, target);
  }

  std::string
  format_number(const double value)
  {
    if (!std::isfinite(value))
      return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << std::setprecision(12) << value;
    return s.str();
  }

  TimeSeriesWriter::TimeSeriesWriter(std::string path)
      : path(std::move(path))
  {
  }

  std::string
  TimeSeriesWriter::header()
  {
    return "t_h,R1_um,R_neck_um,R2_um,r_contact_top_um,r_contact_bottom_um,"
           "R_film_top_um,R_film_bottom_um,V_bridge_um3,V_film_um3,energy,"
           "dt_h,n_cells,n_dofs,wall_s,V_tissue_um3";
  }

  void
  TimeSeriesWriter::restore(const std::vector<ObservableRecord> &saved)
  {
    std::string text;
    rows.clear();
    for (const auto &r : saved)
      {
        text += row_text(r, rows.empty());
        rows.push_back(r);
      }
    write_file_atomically(path, text);
  }

  std::string
  TimeSeriesWriter::row_text(const ObservableRecord &record,
                             const bool              with_header)
  {
    std::ostringstream out;
    if (with_header)
      out << header() << '\n';
    const auto cell = [&out](const std::optional<double> &v) {
      out << ',';
      if (v && std::isfinite(*v))
        out << format_number(*v);
    };
    const auto &r = record;
    out << format_number(r.t_h);
    for (const auto *v : {&r.R1_um,
                          &r.R_neck_um,
                          &r.R2_um,
                          &r.r_contact_top_um,
                          &r.r_contact_bottom_um,
                          &r.R_film_top_um,
                          &r.R_film_bottom_um,
                          &r.V_bridge_um3,
                          &r.V_film_um3,
                          &r.energy,
                          &r.dt_h,
                          &r.n_cells,
                          &r.n_dofs,
                          &r.wall_s,
                          &r.V_tissue_um3})
      cell(*v);
    out << '\n';
    return out.str();
  }

  void
  TimeSeriesWriter::append(const ObservableRecord &record)
  {
    const std::string line = row_text(record, rows.empty());
    rows.push_back(record);
    // One write(2) per row on a file opened for appending: a killed run
    // leaves whole rows, and a row costs the same however long the run.
    const int flags = O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC |
                      (rows.size() == 1 ? O_TRUNC : 0);
    const int fd = ::open(path.c_str(), flags, 0644);
    if (fd < 0)
      throw std::runtime_error("cannot write " + path + ": " +
                               std::strerror(errno));
    const ssize_t written = ::write(fd, line.data(), line.size());
    const int     error   = errno;
    ::close(fd);
    if (written != static_cast<ssize_t>(line.size()))
      throw std::runtime_error("failed writing " + path + ": " +
                               std::strerror(error));
  }

  namespace
  {
    std::string
    json_string(const std::string &s)
    {
      std::string r = "\"";
      for (const char c : s)
        {
          if (c == '"' || c == '\\')
            r += std::string("\\") + c;
          else if (static_cast<unsigned char>(c) < 0x20)
            {
              char code[8];
              std::snprintf(code, sizeof code, "\\u%04x", c);
              r += code;
            }
          else
            r += c;
        }
      return r + "\"";
    }
  } // namespace

  void
  JsonSummary::add(const std::string &key, const double value)
  {
    entries.emplace_back(key,
                         std::isfinite(value) ? format_number(value) : "null");
  }

  void
  JsonSummary::add(const std::string &key, const std::optional<double> value)
  {
    if (value)
      add(key, *value);
    else
      entries.emplace_back(key, "null");
  }

  void
  JsonSummary::add(const std::string &key, const std::string &value)
  {
    entries.emplace_back(key, json_string(value));
  }

  void
  JsonSummary::add(const std::string &key, const char *value)
  {
    add(key, std::string(value));
  }

  void
  JsonSummary::add_null(const std::string &key)
  {
    entries.emplace_back(key, "null");
  }

  void
  JsonSummary::add(const std::string &key, const bool value)
  {
    entries.emplace_back(key, value ? "true" : "false");
  }

  void
  JsonSummary::add(const std::string &key, const long long value)
  {
    entries.emplace_back(key, std::to_string(value));
  }

  void
  JsonSummary::add(const std::string              &key,
                   const std::vector<std::string> &values)
  {
    std::string list = "[";
    for (std::size_t i = 0; i < values.size(); ++i)
      list += (i ? ", " : "") + json_string(values[i]);
    entries.emplace_back(key, list + "]");
  }

  std::string
  JsonSummary::str() const
  {
    std::ostringstream out;
    out << "{\n";
    for (std::size_t i = 0; i < entries.size(); ++i)
      out << "  " << json_string(entries[i].first) << ": " << entries[i].second
          << (i + 1 < entries.size() ? ",\n" : "\n");
    out << "}\n";
    return out.str();
  }

  void
  JsonSummary::write(const std::string &path) const
  {
    write_file_atomically(path, str());
  }

  void
  write_xdmf(const std::string                    &path,
             const std::vector<dealii::XDMFEntry> &entries,
             const unsigned int                    dim)
  {
    const dealii::ReferenceCell cell = dim == 2
                                         ? dealii::ReferenceCells::Quadrilateral
                                         : dealii::ReferenceCells::Hexahedron;
    std::ostringstream          out;
    out << "<?xml version=\"1.0\" ?>\n"
        << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<Xdmf Version=\"2.0\">\n  <Domain>\n"
        << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
           "CollectionType=\"Temporal\">\n";
    for (const auto &entry : entries)
      out << entry.get_xdmf_content(3, cell);
    out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
    write_file_atomically(path, out.str());
  }

  void
  write_pvd(const std::string                                 &path,
            const std::vector<std::pair<double, std::string>> &entries)
  {
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\" "
           "byte_order=\"LittleEndian\">\n  <Collection>\n";
    for (const auto &[t, file] : entries)
      out << "    <DataSet timestep=\"" << format_number(t)
          << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    write_file_atomically(path, out.str());
  }
} // namespace livebridge
