// libFuzzer target for crackmesh's mesh readers (issue 29): each input is written to a
// file of the format CRACKMESH_FUZZ_FORMAT names (stl obj off mesh for surfaces, msh vtu
// inp vmesh for volumes; scripts/fuzz.sh sets it) and read back. A reader must answer
// with a mesh or a geometry::Error; anything else (a crash, a sanitizer report, another
// exception, a hang caught by -timeout, an allocation past -rss_limit_mb) is a bug.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "crackmesh/geometry/io.h"
#include "fuzz_input.h"

namespace {

std::string format;
std::filesystem::path file;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* f = std::getenv("CRACKMESH_FUZZ_FORMAT");
  format = f ? f : "stl";
  const std::string ext = format == "vmesh" ? "mesh" : format;
  file = crackmesh::fuzz::input_file(ext);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return crackmesh::fuzz::run_input(file, data, size, [] {
    if (format == "msh" || format == "vtu" || format == "inp" || format == "vmesh")
      crackmesh::geometry::read_volume(file);
    else
      crackmesh::geometry::read_surface(file);
  });
}
