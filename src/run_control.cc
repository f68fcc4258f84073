#include <livebridge/run_control.h>

#include <csignal>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace livebridge
{
  namespace
  {
    volatile std::sig_atomic_t requested_signal = 0;
    bool                       progress_enabled = true;

    extern "C" void
    record_signal(int signal)
    {
      if (requested_signal == signal)
        {
          // asked twice: stop now, with the shell's code for the signal
          std::signal(signal, SIG_DFL);
          std::raise(signal);
        }
      requested_signal = signal;
    }
  } // namespace

  void
  install_interrupt_handlers()
  {
    std::signal(SIGINT, record_signal);
    std::signal(SIGTERM, record_signal);
  }

  int
  interrupt_signal(MPI_Comm comm)
  {
    int signal = requested_signal;
    if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
      signal = dealii::Utilities::MPI::max(signal, comm);
    return signal;
  }

  std::string
  signal_name(const int signal)
  {
    if (signal == SIGINT)
      return "SIGINT";
    if (signal == SIGTERM)
      return "SIGTERM";
    return "signal " + std::to_string(signal);
  }

  RunInterrupted::RunInterrupted(const int signal)
      : std::runtime_error("interrupted by " + signal_name(signal))
      , signal(signal)
  {
  }

  void
  stop_if_interrupted(MPI_Comm comm)
  {
    if (const int signal = interrupt_signal(comm))
      throw RunInterrupted(signal);
  }

  void
  set_progress_line(const bool enabled)
  {
    progress_enabled = enabled;
  }

  ProgressLine::ProgressLine(std::ostream &out,
                             const double  end_time,
                             const bool    root)
      : out(out)
      , end_time(end_time)
      , enabled(root && progress_enabled)
      , terminal(isatty(STDOUT_FILENO) == 1)
      , start(Clock::now())
      , last(start)
  {
  }

  void
  ProgressLine::update(const double             t,
                       const double             dt,
                       const long long          steps,
                       const long long          rejected,
                       const unsigned long long cells)
  {
    const auto now = Clock::now();
    if (!enabled || now - last < std::chrono::seconds(terminal ? 1 : 5))
      return;
    last              = now;
    const double wall = std::chrono::duration<double>(now - start).count();
    const double done = end_time > 0 ? t / end_time : 1.0;
    std::ostringstream line;
    line << "progress: t = " << std::setprecision(5) << t << " h ("
         << std::fixed << std::setprecision(1) << 100 * done << " %)"
         << std::defaultfloat << std::setprecision(3) << "  dt = " << dt
         << " h  steps = " << steps << " (" << rejected << " rejected)"
         << "  cells = " << cells << "  wall = " << std::setprecision(4) << wall
         << " s";
    if (done > 0 && done < 1)
      line << "  left ~ " << std::setprecision(3) << wall * (1 - done) / done
           << " s";
    if (terminal)
      out << '\r' << line.str() << "\033[K" << std::flush;
    else
      out << line.str() << std::endl;
    shown = true;
  }

  void
  ProgressLine::clear()
  {
    if (terminal && shown)
      out << "\r\033[K" << std::flush;
    shown = false;
  }
} // namespace livebridge
