#pragma once

#include <deal.II/base/data_out_base.h>

#include <deal.II/base/parameter_handler.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace livebridge
{
  /** Where and how often a run writes its results. */
  struct OutputParameters
  {
    /** Output directory; empty means output/<prm file name without .prm>. */
    std::string directory = "";
    /** Interval between output steps [h]. */
    double interval = 1.0;
    /** Phase-field solution files: "vtu" (.vtu per rank, .pvtu, .pvd) or
     *  "hdf5" (one .h5 per output, solution.xdmf). */
    std::string format = "vtu";
    /** Wall clock between checkpoints [min]; 0: none (but on a signal). */
    double checkpoint_interval = 30.0;

    void
    declare(dealii::ParameterHandler &prm);
  };

  /**
   * Write @p contents to @p path through a temporary file in the same
   * directory and a rename, so that a killed run never leaves a truncated
   * file behind.
   */
  void
  write_file_atomically(const std::string &path, const std::string &contents);

  /** One row of timeseries.csv (docs/model.md §4.2); empty optionals print
   * empty. */
  struct ObservableRecord
  {
    double                t_h = 0.0;
    std::optional<double> R1_um, R_neck_um, R2_um, r_contact_top_um,
      r_contact_bottom_um, R_film_top_um, R_film_bottom_um, V_bridge_um3,
      V_film_um3, energy, dt_h, n_cells, n_dofs, wall_s;
    /** int phi: the tissue the budget conserves (V_bridge is the region
     *  phi > 1/2; in the sharp-interface limit the two agree). */
    std::optional<double> V_tissue_um3;
  };

  /**
   * The time series of a run: kept in memory, each row appended to the
   * file by one write.
   */
  class TimeSeriesWriter
  {
  public:
    explicit TimeSeriesWriter(std::string path);

    /** Append a row to the file (the first row also writes the header and
     * truncates the file). */
    void
    append(const ObservableRecord &record);

    const std::vector<ObservableRecord> &
    records() const
    {
      return rows;
    }

    /** Make @p rows the rows so far and rewrite the file with them
     *  (atomically): a resumed run drops the rows after its checkpoint. */
    void
    restore(const std::vector<ObservableRecord> &rows);

    /** The header line of timeseries.csv. */
    static std::string
    header();

  private:
    /** The CSV text of one row (after the header line if @p with_header). */
    static std::string
    row_text(const ObservableRecord &record, bool with_header);

    std::string                   path;
    std::vector<ObservableRecord> rows;
  };

  /**
   * Ordered key/value pairs written as a flat JSON object. Values are stored
   * already encoded (number, string, bool, null).
   */
  class JsonSummary
  {
  public:
    void
    add(const std::string &key, double value);
    void
    add(const std::string &key, std::optional<double> value);
    void
    add(const std::string &key, const std::string &value);
    void
    add(const std::string &key, const char *value);
    /** key: null (a value that does not exist in this run). */
    void
    add_null(const std::string &key);
    void
    add(const std::string &key, bool value);
    void
    add(const std::string &key, long long value);
    /** A list of strings. */
    void
    add(const std::string &key, const std::vector<std::string> &values);

    std::string
    str() const;
    void
    write(const std::string &path) const;

  private:
    std::vector<std::pair<std::string, std::string>> entries;
  };

  /** Format a double with full precision for CSV/JSON. */
  std::string
  format_number(double value);

  /** Write the XDMF file of a series of HDF5 outputs (ParaView, VisIt)
   *  listing @p entries, for quadrilateral (@p dim = 2) or hexahedral
   *  (3) cells; written whole or not at all. */
  void
  write_xdmf(const std::string                    &path,
             const std::vector<dealii::XDMFEntry> &entries,
             unsigned int                          dim);

  /** Write a ParaView .pvd collection of (time, file name) pairs. */
  void
  write_pvd(const std::string                                 &path,
            const std::vector<std::pair<double, std::string>> &entries);
} // namespace livebridge
