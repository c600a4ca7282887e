// libFuzzer target for the CAD entry (issue 29): each input is written to a .step file and
// imported by surface::import_cad (OpenCASCADE's STEP reader, healing, the solids' checks),
// which must answer with a model or a geometry::Error naming the file; a crash, a sanitizer
// report, another exception (OpenCASCADE's own included), a hang caught by -timeout or an
// allocation past -rss_limit_mb is a bug.
#include <cstdint>
#include <filesystem>

#include "crackmesh/surface/cad.h"
#include "fuzz_input.h"

namespace {

std::filesystem::path file;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  file = crackmesh::fuzz::input_file("step");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return crackmesh::fuzz::run_input(file, data, size, [] { crackmesh::surface::import_cad(file); });
}
