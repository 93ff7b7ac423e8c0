// A target with a planted bug, for the replay driver's own test: it aborts, as a target does on a
// finding, on an input that starts with "crash" (fuzz/replay/planted/crash), and accepts
// everything else.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size >= 5 && std::memcmp(data, "crash", 5) == 0) {
        std::fputs("planted: the planted crash\n", stderr);
        std::abort();
    }
    return 0;
}
