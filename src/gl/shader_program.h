// Compiling and linking GL programs from the embedded shader files.
#pragma once

#include <string>
#include <vector>

namespace isocast::gl {

class ShaderProgram {
 public:
  // A compute program from `defines` (lines such as "ISOCAST_STATS 1", pasted as #define after
  // #version) followed by the embedded files in order. A compile or link failure throws
  // std::runtime_error carrying the info log, each location rewritten as "FILE:LINE" (after
  // printing it to stderr), with the GL version and renderer.
  static ShaderProgram compute(const std::vector<std::string>& defines,
                               const std::vector<std::string>& files);
  ShaderProgram() = default;
  ShaderProgram(ShaderProgram&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  ShaderProgram& operator=(ShaderProgram&& o) noexcept;
  ~ShaderProgram();

  unsigned id() const { return id_; }

 private:
  unsigned id_ = 0;
};

// Rewrites the GLSL compilers' "S:L(C)" (Mesa) and "S(L)" (NVIDIA) locations, where S is the
// source string, into "NAME:L". Exposed for the tests.
std::string map_log_locations(const std::string& log, const std::vector<std::string>& names);

}  // namespace isocast::gl
