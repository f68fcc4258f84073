#pragma once

#include <stdexcept>
#include <string>

namespace livebridge
{
  /**
   * Bad user input: a missing file, an unknown or unparsable parameter or a
   * value outside its allowed range. main() prints what() as one line and
   * exits with code 2 before anything is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
        : std::runtime_error(message)
    {
    }
  };

  /**
   * Throw an InputError of the form
   * "FILE: parameter SECTION/NAME = VALUE: ALLOWED".
   */
  [[noreturn]] void
  throw_input_error(const std::string &file,
                    const std::string &parameter,
                    const std::string &value,
                    const std::string &allowed);

  /** Collapse all runs of white space (including new lines) into one blank. */
  std::string
  one_line(const std::string &text);
} // namespace livebridge
