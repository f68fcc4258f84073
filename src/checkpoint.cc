/**
 * Checkpoint slots, the checkpoint clock and the parameter check of a
 * resume.
 */
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <livebridge/checkpoint.h>
#include <livebridge/input_error.h>
#include <livebridge/scene_parameters.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace livebridge
{
  namespace fs = std::filesystem;

  namespace
  {
    /** fsync a file or directory (a checkpoint must survive the machine,
     *  not only the process). */
    void
    sync_path(const fs::path &path)
    {
      const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0)
        return;
      ::fsync(fd);
      ::close(fd);
    }

    /** The sequence number, time and ranks of a slot; false if it is not
     *  complete. */
    bool
    read_marker(const fs::path     &slot,
                unsigned long long &sequence,
                double             &t,
                unsigned int       &ranks)
    {
      std::ifstream in(slot / "complete");
      std::string   key_s, key_t, key_r;
      return static_cast<bool>(in >> key_s >> sequence >> key_t >> t >> key_r >>
                               ranks) &&
             key_s == "sequence" && key_t == "time" && key_r == "ranks";
    }

    const char *slot_names[2] = {"slot_0", "slot_1"};

    /** The complete slot with the highest sequence number (-1: none). */
    int
    newest_slot(const fs::path &directory, unsigned long long &sequence)
    {
      int best = -1;
      sequence = 0;
      for (int k = 0; k < 2; ++k)
        {
          unsigned long long s = 0;
          double             t = 0;
          unsigned int       r = 0;
          if (read_marker(directory / slot_names[k], s, t, r) &&
              (best < 0 || s > sequence))
            {
              best     = k;
              sequence = s;
            }
        }
      return best;
    }
  } // namespace

  CheckpointStore::CheckpointStore(const std::string &output_directory,
                                   const MPI_Comm     comm)
      : directory((fs::path(output_directory) / "checkpoint").string())
      , comm(comm)
  {
    newest_slot(directory, sequence);
  }

  std::string
  CheckpointStore::begin()
  {
    unsigned long long s    = 0;
    const int          last = newest_slot(directory, s);
    const fs::path     slot = fs::path(directory) / slot_names[last == 0];
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        std::error_code error;
        // the marker first: from here on the slot is not complete
        fs::remove(slot / "complete", error);
        sync_path(slot);
        fs::remove_all(slot, error);
        fs::create_directories(slot, error);
        if (error)
          throw std::runtime_error("cannot create checkpoint slot " +
                                   slot.string() + ": " + error.message());
      }
    MPI_Barrier(comm);
    writing = slot.string();
    return writing;
  }

  void
  CheckpointStore::commit(const double t)
  {
    MPI_Barrier(comm); // every rank's part is written
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        const fs::path slot(writing);
        for (const auto &entry : fs::directory_iterator(slot))
          sync_path(entry.path());
        std::ostringstream marker;
        marker.precision(17);
        marker << "sequence " << sequence + 1 << "\ntime " << t << "\nranks "
               << dealii::Utilities::MPI::n_mpi_processes(comm) << '\n';
        const fs::path tmp = slot / ".complete.tmp";
        {
          std::ofstream out(tmp);
          out << marker.str();
          out.flush();
          if (!out)
            throw std::runtime_error("cannot write " + tmp.string());
        }
        sync_path(tmp);
        fs::rename(tmp, slot / "complete");
        sync_path(slot);
      }
    MPI_Barrier(comm);
    ++sequence;
    ++written;
  }

  std::string
  CheckpointStore::newest(const std::string &output_directory)
  {
    const fs::path     directory = fs::path(output_directory) / "checkpoint";
    unsigned long long s         = 0;
    const int          k         = newest_slot(directory, s);
    return k < 0 ? std::string() : (directory / slot_names[k]).string();
  }

  void
  CheckpointStore::describe(const std::string &slot,
                            double            &t,
                            unsigned int      &ranks)
  {
    unsigned long long s = 0;
    if (!read_marker(slot, s, t, ranks))
      throw std::runtime_error("checkpoint " + slot + " is not complete");
  }

  namespace
  {
    double
    wall_seconds()
    {
      return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
    }
  } // namespace

  CheckpointClock::CheckpointClock(const double   interval_minutes,
                                   const MPI_Comm comm)
      : interval_seconds(60 * interval_minutes)
      , comm(comm)
      , last(wall_seconds())
  {
  }

  bool
  CheckpointClock::due() const
  {
    if (!(interval_seconds > 0))
      return false;
    int due = wall_seconds() - last >= interval_seconds;
    MPI_Bcast(&due, 1, MPI_INT, 0, comm);
    return due;
  }

  void
  CheckpointClock::reset()
  {
    last = wall_seconds();
  }

  const std::vector<std::string> &
  resumable_changes()
  {
    static const std::vector<std::string> names = {"Time/End time",
                                                   "Output/Checkpoint interval",
                                                   "Output/Directory"};
    return names;
  }

  namespace
  {
    /** "Section/Name" -> value of every parameter of a handler. */
    std::map<std::string, std::string>
    flatten(const dealii::ParameterHandler &prm)
    {
      std::ostringstream text;
      prm.print_parameters(text, dealii::ParameterHandler::ShortPRM);
      std::istringstream                 in(text.str());
      std::map<std::string, std::string> values;
      std::vector<std::string>           sections;
      std::string                        line;
      const auto                         trim = [](std::string s) {
        const auto a = s.find_first_not_of(" \t");
        const auto b = s.find_last_not_of(" \t");
        return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
      };
      while (std::getline(in, line))
        {
          line = trim(line);
          if (line.rfind("subsection ", 0) == 0)
            sections.push_back(trim(line.substr(11)));
          else if (line == "end" && !sections.empty())
            sections.pop_back();
          else if (line.rfind("set ", 0) == 0)
            {
              const auto  eq   = line.find('=');
              std::string name = trim(line.substr(4, eq - 4));
              std::string path;
              for (const auto &s : sections)
                path += s + "/";
              values[path + name] =
                eq == std::string::npos ? "" : trim(line.substr(eq + 1));
            }
        }
      return values;
    }
  } // namespace

  void
  check_resumable(const SceneParameters &current,
                  const SceneParameters &saved,
                  const std::string     &saved_file)
  {
    const auto  now    = flatten(current.prm);
    const auto  before = flatten(saved.prm);
    const auto &may    = resumable_changes();
    for (const auto &[name, value] : now)
      {
        if (std::find(may.begin(), may.end(), name) != may.end())
          continue;
        const auto        it = before.find(name);
        const std::string old =
          it == before.end() ? std::string("(not set)") : it->second;
        if (old != value)
          throw InputError(current.origin(name) + ": parameter " + name +
                           " = " + value + " differs from the run to resume (" +
                           old + " in " + saved_file +
                           "); a resumed run may change only Time/End time and "
                           "Output/Checkpoint interval");
      }
  }
  DirectoryLock::DirectoryLock(const std::string &directory, MPI_Comm comm)
      : path(directory)
  {
    namespace fs = std::filesystem;
    std::string problem;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        // the lock is on the directory itself: nothing is written into it
        std::error_code error;
        if (!fs::exists(directory, error))
          created = fs::create_directories(directory, error);
        fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd < 0)
          problem =
            directory + ": cannot open it (" + std::strerror(errno) + ")";
        else if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
          {
            problem = directory +
                      ": another livebridge run is using it (a resume or a "
                      "run into it); wait for that run to end or stop it";
            ::close(fd);
            fd = -1;
          }
      }
    problem = dealii::Utilities::MPI::broadcast(comm, problem, 0);
    if (!problem.empty())
      {
        release();
        throw InputError(problem);
      }
  }

  void
  DirectoryLock::release()
  {
    if (fd >= 0)
      ::close(fd); // releases the flock
    fd = -1;
    // a directory made for a run that wrote nothing (bad input) goes again
    std::error_code error;
    if (created && std::filesystem::is_empty(path, error))
      std::filesystem::remove(path, error);
    created = false;
  }

  DirectoryLock::~DirectoryLock()
  {
    release();
  }

} // namespace livebridge
