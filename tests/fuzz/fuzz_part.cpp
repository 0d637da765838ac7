// libFuzzer target: `merge` (app/cli_merge.cpp) over fuzzed part descriptions and part images
// (app/render_part.cpp's reader, the PFM reader, the coverage checks, the memory budget).
#include "tests/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return oc::fuzz::run_part(data, size);
}
