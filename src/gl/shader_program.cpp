#include "gl/shader_program.h"

#include <epoxy/gl.h>

#include <cstdio>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "gl/shader_sources.h"

namespace isocast::gl {

std::string map_log_locations(const std::string& log, const std::vector<std::string>& names) {
  // Each file goes in as its own source string, so the string number names the file and the
  // line numbers are the file's own.
  static const std::regex location(R"(^(ERROR: |WARNING: )?(\d+)(?::|\()(\d+)\)?)");
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, location)) {
      const std::size_t s = std::stoul(m[2].str());
      const std::string name = s < names.size() ? names[s] : "string " + m[2].str();
      line = m[1].str() + name + ":" + m[3].str() + m.suffix().str();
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
  std::string preamble = "#version 450 core\n";
  for (const auto& d : defines) preamble += "#define " + d + "\n";
  std::vector<std::string> names{"<preamble>"};
  std::vector<std::string> texts{preamble};
  for (const auto& f : files) {
    names.push_back("shaders/" + f);
    // #line resets the numbering to the file's own; string numbers stay the file index.
    texts.push_back("#line 1 " + std::to_string(names.size() - 1) + "\n" +
                    std::string(shader_source(f)));
  }
  std::vector<const char*> ptrs;
  for (const auto& t : texts) ptrs.push_back(t.c_str());

  auto fail = [&](const std::string& what, const std::string& log) {
    const std::string msg = what + " (OpenGL " +
                            reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ", " +
                            reinterpret_cast<const char*>(glGetString(GL_RENDERER)) + "):\n" +
                            map_log_locations(log, names);
    std::fprintf(stderr, "isocast: %s", msg.c_str());
    throw std::runtime_error(msg);
  };

  const GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
  glShaderSource(shader, GLsizei(ptrs.size()), ptrs.data(), nullptr);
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
