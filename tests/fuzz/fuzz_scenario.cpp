// libFuzzer target for the scenario parser (issue 29): each input is written to a .yaml file
// and loaded by load_scenario, which must answer with a scenario or a geometry::Error
// naming the file and the place; a crash, a sanitizer report, another exception, a hang
// caught by -timeout or an allocation past -rss_limit_mb is a bug. The inputs exercise YAML
// itself (anchors and aliases, deep nesting, tags, bad UTF-8) and every key of the contract
// (shared/SCENARIO.md): libFuzzer's dictionary (scripts/fuzz.sh) holds the keys.
#include <cstdint>
#include <filesystem>

#include "fuzz_input.h"
#include "scenario.h"

namespace {

std::filesystem::path file;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  file = crackmesh::fuzz::input_file("yaml");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return crackmesh::fuzz::run_input(file, data, size, [] { crackmesh::app::load_scenario(file); });
}
