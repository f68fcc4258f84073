/**
 * livebridge: run a living-capillary-bridge scene from a parameter file.
 *
 *   livebridge [--set "Section/Name=value"]... [--output DIR] FILE.prm
 *   livebridge --print-parameters | --help | --version
 *
 * Exit codes: 0 success, 1 the run failed, 2 bad input (nothing written).
 */
#include <deal.II/base/mpi.h>

#include <livebridge/input_error.h>
#include <livebridge/scene_driver.h>
#include <livebridge/scene_parameters.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  const char *usage =
    "usage: livebridge [--set \"Section/Name=value\"]... [--output DIR] "
    "FILE.prm\n"
    "       livebridge --print-parameters | --help | --version\n"
    "\n"
    "Runs the scene in FILE.prm at the level given by Model/Level and writes\n"
    "timeseries.csv, summary.json and shape files to --output DIR (default:\n"
    "Output/Directory, or output/<FILE without .prm>).\n"
    "  --set \"Section/Name=value\"  override one parameter (repeatable)\n"
    "  --output DIR                 output directory\n"
    "  --print-parameters           every parameter with units and range\n"
    "  --help, --version\n"
    "Exit codes: 0 success, 1 run failed, 2 bad input.\n";

  struct CommandLine
  {
    std::vector<std::string> sets;
    std::string              output, prm_file;
    bool help = false, version = false, print_parameters = false;
  };

  CommandLine
  parse_command_line(const int argc, char **argv)
  {
    using livebridge::InputError;
    CommandLine cl;
    for (int i = 1; i < argc; ++i)
      {
        const std::string arg   = argv[i];
        const auto        value = [&]() -> std::string {
          if (i + 1 >= argc)
            throw InputError("command line: option " + arg + " needs a value");
          return argv[++i];
        };
        if (arg == "--help" || arg == "-h")
          cl.help = true;
        else if (arg == "--version")
          cl.version = true;
        else if (arg == "--print-parameters")
          cl.print_parameters = true;
        else if (arg == "--set")
          cl.sets.push_back(value());
        else if (arg.rfind("--set=", 0) == 0)
          cl.sets.push_back(arg.substr(6));
        else if (arg == "--output")
          cl.output = value();
        else if (arg.rfind("--output=", 0) == 0)
          cl.output = arg.substr(9);
        else if (!arg.empty() && arg[0] == '-')
          throw InputError("command line: unknown option " + arg +
                           " (see livebridge --help)");
        else if (cl.prm_file.empty())
          cl.prm_file = arg;
        else
          throw InputError("command line: more than one parameter file (" +
                           cl.prm_file + ", " + arg + ")");
      }
    if (!cl.help && !cl.version && !cl.print_parameters && cl.prm_file.empty())
      throw InputError("command line: no parameter file given (see "
                       "livebridge --help)");
    return cl;
  }

  std::string
  default_output_directory(const livebridge::SceneParameters &p)
  {
    if (!p.output.directory.empty())
      return p.output.directory;
    return "output/" + std::filesystem::path(p.source()).stem().string();
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               root =
    dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  try
    {
      const CommandLine cl = parse_command_line(argc, argv);
      if (cl.help || cl.version || cl.print_parameters)
        {
          if (root && cl.help)
            std::cout << usage;
          if (root && cl.version)
            std::cout << "livebridge " << LIVEBRIDGE_VERSION << '\n';
          if (root && cl.print_parameters)
            livebridge::SceneParameters().print(std::cout);
          return 0;
        }
      livebridge::SceneParameters parameters;
      parameters.read(cl.prm_file, cl.sets);
      const std::string dir =
        cl.output.empty() ? default_output_directory(parameters) : cl.output;
      livebridge::run_scene(parameters,
                            dir,
                            std::vector<std::string>(argv, argv + argc),
                            root ? std::cout : std::clog);
      return 0;
    }
  catch (const livebridge::InputError &e)
    {
      if (root)
        std::cerr << "livebridge: error: " << e.what() << std::endl;
      return 2;
    }
  catch (const std::exception &e)
    {
      if (root)
        std::cerr << "livebridge: run failed: "
                  << livebridge::one_line(e.what()) << std::endl;
      return 1;
    }
}
