#pragma once

#include <mpi.h>

#include <string>
#include <vector>

namespace boost
{
  namespace archive
  {
    class binary_oarchive;
    class binary_iarchive;
  } // namespace archive
} // namespace boost

namespace livebridge
{
  class SceneParameters;

  /** The archives of a checkpoint's replicated state (boost binary: doubles
   *  are stored bit for bit). */
  using CheckpointOut = boost::archive::binary_oarchive;
  using CheckpointIn  = boost::archive::binary_iarchive;

  /**
   * The checkpoints of a run, in OUTPUT_DIR/checkpoint/: two slots, slot_0
   * and slot_1. A slot is complete once its file `complete` exists; that
   * file is written last, through a temporary file and a rename, and names
   * the checkpoint's sequence number, time and ranks. A new checkpoint goes
   * into the slot that does not hold the newest one, whose `complete` is
   * removed first, so a kill while writing leaves the newest checkpoint
   * whole. All calls are collective over the communicator; rank 0 handles
   * the files every rank shares.
   */
  class CheckpointStore
  {
  public:
    CheckpointStore(const std::string &output_directory, MPI_Comm comm);

    /** The slot the next checkpoint goes into (a directory, emptied). */
    std::string
    begin();
    /** Mark the slot of the last begin() complete, at scene time @p t. */
    void
    commit(double t);

    /** The newest complete slot of @p output_directory; empty if none. */
    static std::string
    newest(const std::string &output_directory);
    /** The scene time and ranks of the complete slot @p slot. */
    static void
    describe(const std::string &slot, double &t, unsigned int &ranks);

    /** Number of checkpoints committed by this store. */
    unsigned int
    n_written() const
    {
      return written;
    }

  private:
    std::string        directory, writing;
    MPI_Comm           comm;
    unsigned long long sequence = 0;
    unsigned int       written  = 0;
  };

  /**
   * When to write a checkpoint: every Output/Checkpoint interval minutes of
   * wall clock (0: never), decided on rank 0 and shared, so every rank
   * writes at the same step.
   */
  class CheckpointClock
  {
  public:
    CheckpointClock(double interval_minutes, MPI_Comm comm);
    /** Has the interval passed since the start or the last reset()?
     *  Collective. */
    bool
    due() const;
    void
    reset();

  private:
    double   interval_seconds;
    MPI_Comm comm;
    double   last;
  };

  /**
   * The parameters of a run to resume must be those it was started with,
   * except for the ones a resumed run may change (Time/End time,
   * Output/Checkpoint interval, Output/Directory). Throws an InputError that
   * names the first parameter that differs, its two values, and
   * @p saved_file.
   */
  void
  check_resumable(const SceneParameters &current,
                  const SceneParameters &saved,
                  const std::string     &saved_file);

  /** The parameters a resumed run may change. */
  const std::vector<std::string> &
  resumable_changes();
  /**
   * Keeps one run at a time in an output directory: rank 0 holds an
   * advisory lock (flock) on the directory itself from before the run reads
   * or removes anything there until the lock is destroyed or the process
   * ends, however it ends. A directory that another running livebridge
   * holds (a run into it, a resume of it) is refused (InputError). Nothing
   * is written into the directory; one that did not exist is made for the
   * lock and removed again if the run leaves it empty (bad input).
   * Collective over @p comm.
   */
  class DirectoryLock
  {
  public:
    DirectoryLock(const std::string &directory, MPI_Comm comm);
    ~DirectoryLock();
    DirectoryLock(const DirectoryLock &) = delete;
    DirectoryLock &
    operator=(const DirectoryLock &) = delete;

  private:
    /** Unlock; remove the directory if this lock made it and it is
     *  still empty. */
    void
    release();

    std::string path;
    int         fd      = -1;
    bool        created = false;
  };
} // namespace livebridge
