#include "lpvimo/core/error.hpp"

#include <sstream>

namespace lpvimo {

std::string message_number(double value) {
  std::ostringstream o;
  o << value;
  return o.str();
}

}  // namespace lpvimo
