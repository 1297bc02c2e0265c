// File helpers: every output is written to a temporary file beside it and renamed into place.
#pragma once
#include <string>

namespace popup90 {

std::string read_text_file(const std::string& path);  // throws Error naming the file
void write_file_atomic(const std::string& path, const std::string& content);
void ensure_directory(const std::string& dir);        // mkdir -p, Error if impossible
bool file_exists(const std::string& path);

// A temporary path in the same folder as `path` (for atomic replacement by rename).
std::string temp_path_beside(const std::string& path);
void rename_into_place(const std::string& from, const std::string& to);

}  // namespace popup90
