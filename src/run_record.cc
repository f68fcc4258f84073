#include <deal.II/base/mpi.h>

#include <livebridge/output.h>
#include <livebridge/run_record.h>

#include <ctime>
#include <filesystem>
#include <sstream>

namespace livebridge
{
  void
  write_run_record(const SceneParameters          &parameters,
                   const std::string              &output_directory,
                   const std::vector<std::string> &command_line)
  {
    if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
      return;

    std::ostringstream prm;
    prm << "# The parameters of a LiveBridge run, --set overrides included.\n"
        << "# Rerun it with: livebridge --output DIR parameters.prm\n";
    parameters.prm.print_parameters(prm, dealii::ParameterHandler::PRM);
    write_file_atomically(output_directory + "/parameters.prm", prm.str());

    const std::time_t now = std::time(nullptr);
    std::tm           utc{};
    gmtime_r(&now, &utc);
    char start_time[32];
    std::strftime(start_time, sizeof start_time, "%Y-%m-%dT%H:%M:%SZ", &utc);

    std::string parameter_file = parameters.source();
    if (std::filesystem::exists(parameter_file))
      parameter_file =
        std::filesystem::absolute(parameter_file).lexically_normal().string();

    JsonSummary info;
    info.add("version", source_version());
    info.add("command_line", command_line);
    info.add("parameter_file", parameter_file);
    info.add("ranks",
             static_cast<long long>(
               dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)));
    info.add("start_time", start_time);
    info.write(output_directory + "/run_info.json");
  }
} // namespace livebridge
