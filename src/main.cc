/**
 * livebridge: run a living-capillary-bridge scene from a parameter file.
 *
 *   livebridge [--set "Section/Name=value"]... [--output DIR [--overwrite]]
 *              FILE.prm
 *   livebridge --resume DIR [--set "Time/End time=T"] [FILE.prm]
 *   livebridge --print-parameters | --help | --version
 *
 * Exit codes: 0 success, 1 the run failed, 2 bad input (nothing written),
 * 128 + N stopped by signal N (SIGINT 130, SIGTERM 143; outputs written).
 * An exception on some MPI ranks only aborts the job (MPI_Abort with the
 * same code) instead of leaving the others waiting.
 */
#include <deal.II/base/mpi.h>

#include <livebridge/checkpoint.h>
#include <livebridge/input_error.h>
#include <livebridge/level_check.h>
#include <livebridge/run_control.h>
#include <livebridge/scene_driver.h>
#include <livebridge/scene_parameters.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace
{
  const char *usage =
    "usage: livebridge [--set \"Section/Name=value\"]... [--output DIR "
    "[--overwrite]] FILE.prm\n"
    "       livebridge --resume DIR [--set \"Time/End time=T\"] [FILE.prm]\n"
    "       livebridge --print-parameters | --help | --version\n"
    "\n"
    "Runs the scene in FILE.prm at the level given by Model/Level and writes\n"
    "timeseries.csv, summary.json and shape files to --output DIR (default:\n"
    "Output/Directory, or output/<FILE without .prm>).\n"
    "  --set \"Section/Name=value\"  override one parameter (repeatable)\n"
    "  --output DIR                 output directory (new, empty, or one\n"
    "                               that holds no run)\n"
    "  --overwrite                  reuse an output directory that holds a\n"
    "                               run: its files are removed first\n"
    "  --resume DIR                 continue the run in DIR from its newest\n"
    "                               checkpoint (DIR/parameters.prm, or\n"
    "                               FILE.prm if given: the same physics)\n"
    "  --quiet                      no progress line between outputs\n"
    "  --print-parameters           every parameter with units and range\n"
    "  --help, --version\n"
    "Exit codes: 0 success, 1 run failed, 2 bad input, 130/143 stopped by\n"
    "SIGINT/SIGTERM (outputs written, summary.json status \"interrupted\").\n";

  struct CommandLine
  {
    std::vector<std::string> sets;
    std::string              output, prm_file, resume;
    bool help = false, version = false, print_parameters = false,
         overwrite = false, quiet = false;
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
        else if (arg == "--overwrite")
          cl.overwrite = true;
        else if (arg == "--quiet")
          cl.quiet = true;
        else if (arg == "--resume")
          cl.resume = value();
        else if (arg.rfind("--resume=", 0) == 0)
          cl.resume = arg.substr(9);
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
    if (!cl.help && !cl.version && !cl.print_parameters &&
        cl.prm_file.empty() && cl.resume.empty())
      throw InputError("command line: no parameter file given (see "
                       "livebridge --help)");
    if (!cl.resume.empty() && (!cl.output.empty() || cl.overwrite))
      throw InputError("command line: --resume DIR continues the run in DIR; "
                       "it takes no --output or --overwrite");
    return cl;
  }

  std::string
  default_output_directory(const livebridge::SceneParameters &p)
  {
    if (!p.output.directory.empty())
      return p.output.directory;
    return "output/" + std::filesystem::path(p.source()).stem().string();
  }

  /** Whether a file name is one a run writes into its output directory. */
  bool
  is_run_file(const std::string &name)
  {
    namespace fs                                = std::filesystem;
    static const std::vector<std::string> names = {"timeseries.csv",
                                                   "summary.json",
                                                   "solver_statistics.json",
                                                   "run_info.json",
                                                   "parameters.prm"};
    const std::string extension = fs::path(name).extension().string();
    return std::find(names.begin(), names.end(), name) != names.end() ||
           extension == ".vtu" || extension == ".pvtu" || extension == ".pvd" ||
           extension == ".h5" || extension == ".xdmf" ||
           (name.size() > 1 && name[0] == '.' &&
            name.find(".tmp") != std::string::npos);
  }

  /**
   * An output directory must be new, empty, or hold no run; with
   * --overwrite, the files of the run it holds are removed (nothing else).
   * Rank 0 decides and tells the others, so that no rank sees the files
   * another rank has begun to write.
   */
  void
  prepare_output_directory(const std::string &directory,
                           const bool         overwrite,
                           const bool         root)
  {
    namespace fs = std::filesystem;
    std::string problem;
    if (root)
      {
        std::error_code       error;
        std::vector<fs::path> run_files;
        if (fs::exists(directory, error) && !fs::is_directory(directory, error))
          problem = "--output " + directory + ": not a directory";
        else if (fs::exists(directory, error))
          for (const auto &entry : fs::directory_iterator(directory, error))
            if ((entry.is_regular_file(error) &&
                 is_run_file(entry.path().filename().string())) ||
                (entry.is_directory(error) &&
                 entry.path().filename() == "checkpoint"))
              run_files.push_back(entry.path());
        if (!run_files.empty() && !overwrite)
          problem = "--output " + directory + ": holds another run (" +
                    run_files.front().filename().string() +
                    "); choose a new directory or pass --overwrite";
        else
          for (const auto &file : run_files)
            fs::remove_all(file, error);
      }
    problem = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, problem, 0);
    if (!problem.empty())
      throw livebridge::InputError(problem);
  }

  /**
   * The parameters of a resume: those the run in --resume DIR was started
   * with (DIR/parameters.prm, or FILE.prm if given, with the --set
   * overrides), refused if they change more than End time and the
   * checkpoint interval, or if a phase-field run wrote no checkpoint.
   */
  void
  check_resume(const CommandLine           &cl,
               livebridge::SceneParameters &parameters,
               const bool                   root)
  {
    namespace fs = std::filesystem;
    using livebridge::InputError;
    const std::string saved_file = cl.resume + "/parameters.prm";
    if (!fs::is_regular_file(saved_file))
      throw InputError("--resume " + cl.resume +
                       ": no parameters.prm there (not a LiveBridge output "
                       "directory)");
    livebridge::SceneParameters saved;
    saved.read(saved_file, {});
    parameters.read(cl.prm_file.empty() ? saved_file : cl.prm_file, cl.sets);
    // both as a fresh run records them (a run made before the record held
    // the absolute path resumes from where it was started)
    livebridge::make_mesh_file_absolute(saved);
    livebridge::make_mesh_file_absolute(parameters);
    livebridge::check_resumable(parameters, saved, saved_file);
    livebridge::check_level(parameters);
    if (parameters.model.level != "phasefield")
      return; // a reduced level reruns (a second)
    const std::string slot = livebridge::CheckpointStore::newest(cl.resume);
    if (slot.empty())
      throw InputError(
        "--resume " + cl.resume + ": no complete checkpoint in " + cl.resume +
        "/checkpoint (the run wrote none: Output/Checkpoint "
        "interval = " +
        std::to_string(saved.output.checkpoint_interval) + " min)");
    double       t     = 0;
    unsigned int ranks = 0;
    livebridge::CheckpointStore::describe(slot, t, ranks);
    const unsigned int here =
      dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
    if (root && ranks != here)
      std::cout << "livebridge: the checkpoint was written on " << ranks
                << " rank(s), resumed on " << here
                << ": p4est repartitions the mesh (results agree to the "
                   "solver tolerances, not bit for bit)"
                << std::endl;
  }

  /**
   * End a failed run on every rank. If every rank failed (they reach this
   * point within 10 s: a non-blocking barrier on a communicator of its own
   * completes), rank 0 prints @p message and all return @p code. A rank
   * that failed alone prints it and aborts the job: the other ranks wait
   * in a collective call for it and would never return.
   */
  int
  end_failed_run(const int          code,
                 const std::string &message,
                 const MPI_Comm     failure_comm)
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(failure_comm, &rank);
    MPI_Comm_size(failure_comm, &size);
    if (size > 1)
      {
        MPI_Request request;
        MPI_Ibarrier(failure_comm, &request);
        const auto start = std::chrono::steady_clock::now();
        int        all   = 0;
        while (!all && std::chrono::steady_clock::now() - start <
                         std::chrono::seconds(10))
          {
            MPI_Test(&request, &all, MPI_STATUS_IGNORE);
            if (!all)
              std::this_thread::sleep_for(std::chrono::milliseconds(10));
          }
        if (!all)
          {
            std::cerr << message << " (on rank " << rank
                      << " only: the job is aborted)" << std::endl;
            MPI_Abort(MPI_COMM_WORLD, code);
          }
      }
    if (rank == 0)
      std::cerr << message << std::endl;
    return code;
  }

  /** A duplicate of MPI_COMM_WORLD for end_failed_run(), freed before
   *  MPI_Finalize. */
  struct FailureCommunicator
  {
    MPI_Comm comm;
    FailureCommunicator()
    {
      MPI_Comm_dup(MPI_COMM_WORLD, &comm);
    }
    ~FailureCommunicator()
    {
      MPI_Comm_free(&comm);
    }
  };
} // namespace

namespace
{
  /**
   * A process started without an MPI launcher is a single rank with no
   * peers to talk to. Open MPI then still probes its network transports
   * (UCX) in MPI_Init, about 0.2 s of every start; its ob1 layer skips
   * that. The environment's own choice (OMPI_MCA_pml) is kept.
   */
  void
  skip_network_probe_for_singletons()
  {
    for (const char *launched :
         {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
      if (std::getenv(launched) != nullptr)
        return;
    setenv("OMPI_MCA_pml", "ob1", /*overwrite=*/0);
  }

  /**
   * Open MPI's MPI-IO (ompio) guards a file's shared file pointer with a
   * named POSIX semaphore, /dev/shm/sem.OMPIO_<file name>, one for every
   * process on the machine that opens a file of that name. A run killed while
   * it holds it (SIGKILL during a checkpoint) leaves it taken, and then every
   * later MPI_File_open of a checkpoint file of that name on the machine
   * waits for ever. The checkpoints (p4est's save and load) never use the
   * shared file pointer, so that component ("sm") is left out; Open MPI then
   * takes one that locks with fcntl, which the kernel releases when a
   * process dies. The environment's own choice (OMPI_MCA_sharedfp) is kept.
   */
  void
  no_shared_file_pointer_semaphores()
  {
    setenv("OMPI_MCA_sharedfp", "^sm", /*overwrite=*/0);
  }
} // namespace

int
main(int argc, char **argv)
{
  skip_network_probe_for_singletons();
  no_shared_file_pointer_semaphores();
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const FailureCommunicator                failure;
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
      std::string                 dir;
      // one run at a time in an existing directory (a resume, an
      // overwrite), taken before anything there is read or removed
      std::optional<livebridge::DirectoryLock> lock;
      if (cl.resume.empty())
        {
          parameters.read(cl.prm_file, cl.sets);
          dir = cl.output.empty() ? default_output_directory(parameters)
                                  : cl.output;
          livebridge::check_level(parameters);
          livebridge::make_mesh_file_absolute(parameters);
          lock.emplace(dir, MPI_COMM_WORLD);
          prepare_output_directory(dir, cl.overwrite, root);
        }
      else
        {
          dir = cl.resume;
          lock.emplace(dir, MPI_COMM_WORLD);
          check_resume(cl, parameters, root);
        }
      livebridge::set_progress_line(!cl.quiet);
      livebridge::install_interrupt_handlers();
      const livebridge::RunResult result =
        livebridge::run_scene(parameters,
                              dir,
                              std::vector<std::string>(argv, argv + argc),
                              root ? std::cout : std::clog,
                              !cl.resume.empty());
      if (result.interrupt_signal)
        {
          if (root)
            std::cerr << "livebridge: " << result.failure_reason
                      << " (outputs up to then are in " << dir << ")"
                      << std::endl;
          return 128 + result.interrupt_signal;
        }
      return 0;
    }
  catch (const livebridge::InputError &e)
    {
      return end_failed_run(2,
                            std::string("livebridge: error: ") + e.what(),
                            failure.comm);
    }
  catch (const std::exception &e)
    {
      return end_failed_run(1,
                            "livebridge: run failed: " +
                              livebridge::one_line(e.what()),
                            failure.comm);
    }
}
