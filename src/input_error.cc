#include <livebridge/input_error.h>

#include <sstream>

namespace livebridge
{
  void
  throw_input_error(const std::string &file,
                    const std::string &parameter,
                    const std::string &value,
                    const std::string &allowed)
  {
    throw InputError(file + ": parameter " + parameter + " = " + value + ": " +
                     allowed);
  }

  std::string
  one_line(const std::string &text)
  {
    std::istringstream in(text);
    std::string        word, result;
    while (in >> word)
      result += (result.empty() ? "" : " ") + word;
    return result;
  }
} // namespace livebridge
