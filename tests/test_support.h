// Small helpers shared by the tests.
#pragma once

#include <string>

namespace isocast::test {

// A path for a scratch file, in a folder of this test binary's own (created on first use).
std::string temp_path(const std::string& name);

// Where the sample data lives: $ISOCAST_DATA_DIR, else <source>/data.
std::string data_dir();

}  // namespace isocast::test
