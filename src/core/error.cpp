#include "isocast/error.h"

#include <cstdio>

namespace isocast {

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

void throw_file_error(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

}  // namespace isocast
