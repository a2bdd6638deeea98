#include "gl/shader_program.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "gl/shader_sources.h"

namespace isocast::gl {

std::string map_log_locations(const std::string& log, const std::vector<SourceSpan>& spans) {
  static const std::regex location(R"(^(ERROR: |WARNING: )?(\d+)(?::|\()(\d+)\)?)");
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, location)) {
      const int global = std::stoi(m[3].str());
      std::string where = "line " + m[3].str();
      for (const auto& s : spans)
        if (global >= s.first_line && global < s.first_line + s.lines)
          where = s.name + ":" + std::to_string(global - s.first_line + 1);
      line = m[1].str() + where + m.suffix().str();
    }
    out += line + "\n";
  }
  return out;
}

ShaderProgram::~ShaderProgram() {
  if (id_) glDeleteProgram(id_);
}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteProgram(id_);
    id_ = o.id_;
    o.id_ = 0;
  }
  return *this;
}

ShaderProgram ShaderProgram::compute(const std::vector<std::string>& defines,
                                     const std::vector<std::string>& files) {
  std::string source = "#version 450 core\n";
  for (const auto& d : defines) source += "#define " + d + "\n";
  auto count_lines = [](std::string_view t) {
    return int(std::count(t.begin(), t.end(), '\n')) + (t.empty() || t.back() == '\n' ? 0 : 1);
  };
  std::vector<SourceSpan> spans{{"<preamble>", 1, count_lines(source)}};
  for (const auto& f : files) {
    const std::string_view text = shader_source(f);
    spans.push_back(
        {"shaders/" + f, spans.back().first_line + spans.back().lines, count_lines(text)});
    source += text;
    if (!text.empty() && text.back() != '\n') source += '\n';
  }
  const char* ptr = source.c_str();

  auto fail = [&](const std::string& what, const std::string& log) {
    const std::string msg = what + " (OpenGL " +
                            reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
                            reinterpret_cast<const char*>(glGetString(GL_RENDERER)) + "):\n" +
                            map_log_locations(log, spans);
    std::fprintf(stderr, "isocast: %s", msg.c_str());
    throw std::runtime_error(msg);
  };

  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  glShaderSource(shader, 1, &ptr, nullptr);
  glCompileShader(shader);
  GLint ok = 0, len = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(shader, len, nullptr, log.data());
    glDeleteShader(shader);
    std::string which;
    for (const auto& f : files) which += (which.empty() ? "" : " + ") + f;
    fail("compute shader " + which + " failed to compile", log.c_str());
  }
  ShaderProgram p;
  p.id_ = glCreateProgram();
  glAttachShader(p.id_, shader);
  glLinkProgram(p.id_);
  glDeleteShader(shader);
  glGetProgramiv(p.id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    glGetProgramiv(p.id_, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(p.id_, len, nullptr, log.data());
    fail("compute program failed to link", log.c_str());
  }
  return p;
}

}  // namespace isocast::gl
