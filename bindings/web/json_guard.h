// The session's calls answer the page in JSON: a thrown error becomes {"error": message}.
#pragma once

#include <exception>
#include <nlohmann/json.hpp>
#include <string>

namespace isocast::web {

// Runs f, returning its JSON text, or {"error": message} for what it throws.
template <class F>
std::string guarded(F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    return nlohmann::ordered_json{{"error", e.what()}}.dump();
  }
}

}  // namespace isocast::web
