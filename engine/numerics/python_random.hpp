// CPython 3.11's `random.Random`, reproduced exactly, so that a world written after a Python
// simulator draws the same numbers from the same seed on every machine: the Mersenne Twister
// MT19937 (Matsumoto & Nishimura, 1998) seeded by `init_by_array` from the seed's magnitude split
// into 32-bit words, least significant first (seed 0 is the key [0]), and the module's algorithms
// above it: `random()` (53 bits from two words), `getrandbits`, `_randbelow` by rejection on
// getrandbits(bit_length(n)), `randrange`, `choice` and `shuffle` (Fisher–Yates from the end).
// A value type: copying it copies the stream; it holds no global state.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ethos::num {

// The longest seed text accepted (decimal digits, a sign aside).
inline constexpr std::size_t max_seed_digits = 4096;

// A seed's magnitude as CPython keys the generator with it: 32-bit words, least significant
// first, without high zero words; [0] for zero. Nothing when the text is not a decimal integer
// (an optional '-' then 1 to max_seed_digits digits).
std::optional<std::vector<std::uint32_t>> seed_key(std::string_view decimal);

// What seed_key accepts, for the error that refuses a seed: "expected an integer seed (…)".
std::string seed_expected();

// The key of |n| * 2^64 + low, where `key` is n's (seed_key): the words of `low` below those of n,
// without high zero words ([0] for zero). A run's tie-break at step s is seeded with
// step_key(key of the run's seed, s), that is CPython's random.seed(abs(seed) * 2**64 + s).
std::vector<std::uint32_t> step_key(std::span<const std::uint32_t> key, std::uint64_t low);

class PythonRandom {
public:
    // random.seed(n) for the integer n whose key (seed_key) is `key`; an empty key is [0].
    explicit PythonRandom(std::span<const std::uint32_t> key);
    // random.seed(n) for a 64-bit n.
    static PythonRandom from_int(std::int64_t seed);

    // One 32-bit output of MT19937 (genrand_uint32).
    std::uint32_t next_word();
    // random.random(): a double in [0, 1), a multiple of 2^-53.
    double random();
    // random.getrandbits(k) for 0 <= k <= 64 (the words CPython would fill, as one integer).
    std::uint64_t getrandbits(unsigned k);
    // random._randbelow(n): uniform in [0, n); 0 when n is 0 (CPython's too, drawing nothing).
    std::uint64_t randbelow(std::uint64_t n);

    // Why a randrange is refused (CPython's ValueError), as ethos says it.
    enum class RangeError : std::uint8_t { none, empty, zero_step };
    struct Drawn {
        std::int64_t value = 0;
        RangeError error = RangeError::none;
    };
    // random.randrange(stop) and random.randrange(start, stop, step), over 64-bit ints.
    Drawn randrange(std::int64_t stop);
    Drawn randrange(std::int64_t start, std::int64_t stop, std::int64_t step = 1);

    // random.shuffle: the permutation it makes of n items, as the index each place takes, applied
    // to `items` in place.
    template <class T>
    void shuffle(std::vector<T>& items) {
        for (std::size_t i = items.size(); i > 1; --i) {
            const auto j = static_cast<std::size_t>(randbelow(i));
            std::swap(items[i - 1], items[j]);
        }
    }

private:
    static constexpr std::size_t n_ = 624;
    void init_genrand(std::uint32_t s);
    void refill();
    std::array<std::uint32_t, n_> mt_{};
    std::size_t index_ = n_ + 1;
};

}  // namespace ethos::num
