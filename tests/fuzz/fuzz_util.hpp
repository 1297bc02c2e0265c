// Shared by the fuzz targets: inputs that need a file get one per process.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

#include <unistd.h>

namespace popup90::fuzz {

inline std::string write_temp(const uint8_t* data, size_t size, const char* ext) {
  const std::string path = "/tmp/popup90_fuzz_" + std::to_string(getpid()) + ext;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace popup90::fuzz
