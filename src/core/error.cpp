#include "isocast/error.h"

namespace isocast {

void throw_file_error(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

}  // namespace isocast
