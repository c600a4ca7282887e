// The libFuzzer targets' shared steps: each input written to a file of this process's own
// (in the temporary folder, named by the pid and the extension the reader takes) and read,
// a geometry::Error being the refusal bad input must get.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

#include "crackmesh/geometry/error.h"

namespace crackmesh::fuzz {

// (Removed when the process exits normally.)
inline std::filesystem::path input_file(const std::string& extension) {
  static std::filesystem::path file;
  file = std::filesystem::temp_directory_path() / ("crackmesh_fuzz_" + std::to_string(::getpid()) + "." + extension);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove(file, ec);
  });
  return file;
}

// Writes the input to `file`, whole (an empty input makes an empty file).
inline void write_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) std::abort();
  if (size && std::fwrite(data, 1, size, out) != size) std::abort();
  std::fclose(out);
}

// One input: written to `file`, then `read` (which reads `file`); anything but a
// geometry::Error escaping it reaches libFuzzer, which reports it.
inline int run_input(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size,
                     const std::function<void()>& read) {
  write_input(file, data, size);
  try {
    read();
  } catch (const geometry::Error& e) {
    // a refusal (CRACKMESH_FUZZ_LOG=1 prints it: what came before a timeout, say)
    static const bool log = std::getenv("CRACKMESH_FUZZ_LOG") != nullptr;
    if (log) std::fprintf(stderr, "refused: %s\n", e.what());
  }
  return 0;
}

}  // namespace crackmesh::fuzz
