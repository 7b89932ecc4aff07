// libFuzzer target: see fuzz_targets.h. Run through tests/fuzz/run.sh.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    subdisp::fuzz::mesh(data, size);
    return 0;
}
