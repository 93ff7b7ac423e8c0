// Counts the heap allocations of this process: the bench's global operator new (every form of
// it) goes through one counter, so that a benchmark can say how many allocations one decision
// makes. Only bench binaries link it; the engine never sees it.
#pragma once

#include <cstdint>

namespace ethos::bench {

// The allocations (calls of operator new, every form) since the process began.
std::uint64_t allocations();

}  // namespace ethos::bench
