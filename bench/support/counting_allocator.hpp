// Counts the heap allocations of this process: the bench's global operator new (every form of
// it) goes through one counter, so that a benchmark can say how many allocations one decision
// makes. Only bench binaries link it; the engine never sees it. Built with
// ETHOS_BENCH_NO_COUNTING (the sanitizer builds), it replaces nothing and counts nothing.
#pragma once

#include <cstdint>

namespace ethos::bench {

// Whether this build counts (not under a sanitizer, whose runtime owns operator new).
bool counting_allocations();

// The allocations (calls of operator new, every form) since the process began; 0 when not counting.
std::uint64_t allocations();

}  // namespace ethos::bench
