// Errors. Two kinds, as in pbrt and Open VKL: bad input (a file, an option, a GPU limit)
// raises InputError with a message naming what and where; broken invariants are checks.
#pragma once

#include <stdexcept>
#include <string>

namespace isocast {

// Bad input from the user: a file, an argument, a resource limit. The CLI exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number as messages print it: up to 6 significant digits, no trailing zeros ("0.25", "1e-09").
std::string number_text(double value);

// Builds "FILE: what" so every reader names the file the same way.
[[noreturn]] void throw_file_error(const std::string& path, const std::string& what);

}  // namespace isocast
