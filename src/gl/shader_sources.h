// The shader files of shaders/, embedded into the binary at build time
// (cmake/embed_shaders.cmake writes the definitions into the build folder).
#pragma once

#include <string_view>

namespace isocast::gl {

// The text of shaders/NAME (e.g. "raycast.comp"); throws std::logic_error for an unknown name.
std::string_view shader_source(std::string_view name);

}  // namespace isocast::gl
