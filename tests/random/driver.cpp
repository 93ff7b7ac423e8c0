// The draws tests/random/python_random.py compares with CPython's: for each seed given (decimal
// text of any size), one line per kind of draw, each value printed exactly (random() as the
// integer x·2^53).
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "engine/numerics/python_random.hpp"

namespace {

using ethos::num::PythonRandom;

void draws(const char* label, int count, auto draw) {
    std::string line = label;
    for (int i = 0; i < count; ++i) line += ' ' + std::to_string(draw(i));
    std::puts(line.c_str());
}

std::int64_t value(PythonRandom::Drawn d) { return d.value; }

}  // namespace

int main(int argc, char** argv) {
    constexpr std::int64_t big[] = {(std::int64_t{1} << 40) + 12345, 3 * (std::int64_t{1} << 33) + 1,
                                    (std::int64_t{1} << 62) + 7, 1'000'000'000'000'000'009};
    for (int a = 1; a < argc; ++a) {
        const auto key = ethos::num::seed_key(argv[a]);
        if (!key) {
            std::fprintf(stderr, "not a seed: %s\n", argv[a]);
            return 2;
        }
        PythonRandom rng(*key);
        std::printf("seed %s\n", argv[a]);
        draws("random", 1000, [&](int) { return static_cast<std::uint64_t>(rng.random() * 9007199254740992.0); });
        draws("big", 1000, [&](int i) { return value(rng.randrange(big[i % 4])); });
        draws("small", 1000, [&](int i) { return value(rng.randrange(i % 10 + 1)); });
        draws("step", 200, [&](int) { return value(rng.randrange(-50, 50, 7)); });
        draws("down", 200, [&](int) { return value(rng.randrange(100, -100, -3)); });
        draws("wide", 100, [&](int) { return value(rng.randrange(INT64_MIN, INT64_MAX)); });
        draws("wide5", 100, [&](int) { return value(rng.randrange(INT64_MIN, INT64_MAX, 5)); });
        draws("choice", 1000, [&](int) { return rng.randbelow(13); });
        draws("bits", 20, [&](int i) { return rng.getrandbits(static_cast<unsigned>(i * 3 + 7)); });
        std::vector<int> items(1200);
        std::iota(items.begin(), items.end(), 0);
        rng.shuffle(items);
        draws("shuffle", 1200, [&](int i) { return items[static_cast<std::size_t>(i)]; });
        draws("after", 5, [&](int) { return rng.next_word(); });
    }
    return 0;
}
