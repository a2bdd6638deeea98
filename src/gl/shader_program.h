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
  // printing it to stderr), with the GL version and renderer. The files go in as one string
  // (drivers number the lines of several strings differently), mapped back on the host.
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

// One file's place in the source handed to the compiler: its lines first_line ..
// first_line + lines - 1 (1-based) of the single concatenated string.
struct SourceSpan {
  std::string name;
  int first_line = 1, lines = 0;
};

// Rewrites the GLSL compilers' "0:L(C)" (Mesa) and "0(L)" (NVIDIA) locations, L a line of the
// concatenated source, into "NAME:LINE" of the file it came from. Exposed for the tests.
std::string map_log_locations(const std::string& log, const std::vector<SourceSpan>& spans);

}  // namespace isocast::gl
