#ifndef livebridge_run_control_h
#define livebridge_run_control_h

#include <deal.II/base/mpi.h>

#include <chrono>
#include <ostream>
#include <stdexcept>
#include <string>

namespace livebridge
{
  /**
   * SIGINT and SIGTERM ask a run to stop: the handler only records the
   * signal, and every level checks for it between steps, writes its outputs
   * with summary.json status "interrupted", and exits with 128 + the signal
   * number (130, 143). A second signal of the same kind ends the process at
   * once.
   */
  void
  install_interrupt_handlers();

  /** The signal that asked the run to stop on any rank of comm (0: none).
   *  Collective when comm has more than one rank. */
  int
  interrupt_signal(MPI_Comm comm = MPI_COMM_SELF);

  /** "SIGINT", "SIGTERM" or "signal N". */
  std::string
  signal_name(int signal);

  /** Thrown by a level's time loop when a signal asked the run to stop. */
  class RunInterrupted : public std::runtime_error
  {
  public:
    explicit RunInterrupted(int signal);
    int signal;
  };

  /** Throws RunInterrupted if a signal asked the run to stop. */
  void
  stop_if_interrupted(MPI_Comm comm = MPI_COMM_SELF);

  /** Turn the progress line off (livebridge --quiet) or on. */
  void
  set_progress_line(bool enabled);

  /**
   * A line of progress on a long run, at most every few seconds of wall
   * time: simulated time, its share of the end time, dt, steps (rejected),
   * cells, wall time and an estimate of the time left. On a terminal it
   * rewrites one line; otherwise it prints plain lines.
   */
  class ProgressLine
  {
  public:
    ProgressLine(std::ostream &out, double end_time, bool root);

    /** Show the state after a step if the last line is old enough. */
    void
    update(double             t,
           double             dt,
           long long          steps,
           long long          rejected,
           unsigned long long cells);

    /** Clear the terminal line before other output goes to the stream. */
    void
    clear();

  private:
    using Clock = std::chrono::steady_clock;
    std::ostream     &out;
    const double      end_time;
    const bool        enabled, terminal;
    Clock::time_point start, last;
    bool              shown = false;
  };
} // namespace livebridge

#endif
