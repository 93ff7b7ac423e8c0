// CPython's random.Random (engine/numerics/python_random.hpp) against values computed once with
// Debian's python3 3.11 and pinned here: seeding by init_by_array from seeds that are 0, negative,
// above 2^64 and given as decimal text, random(), randrange, getrandbits(64) and shuffle. The
// many-seed comparison is tests/random/python_random.py.
#include <doctest/doctest.h>

#include <cstdint>
#include <numeric>
#include <vector>

#include "engine/numerics/python_random.hpp"

namespace ethos::num {
namespace {

struct Pinned {
    const char* seed;
    double random[3];
    std::int64_t big, small, stepped;
    std::uint64_t bits64;
    int shuffled[10];
    std::uint32_t after;
};

// python3 -c 'r = random.Random(S); [r.random() for _ in range(3)], r.randrange(2**40 + 12345),
//   r.randrange(10), r.randrange(-5, 20, 3), r.getrandbits(64); x = list(range(10)); r.shuffle(x); r.getrandbits(32)'
constexpr Pinned pinned[] = {
    {"0", {0x1.b0580f98a7dbep-1, 0x1.84129978f9c1ap-1, 0x1.aeaa51052e978p-2}, 1067347797602, 6, 7, 8791662011684601223U,
     {9, 4, 8, 6, 0, 1, 7, 2, 3, 5}, 1332073689U},
    {"-7", {0x1.4b9ad0f953a6ep-2, 0x1.34f0696513270p-3, 0x1.4d474883171ffp-1}, 208460025899, 5, -5, 9360537168593968532U,
     {2, 5, 4, 7, 8, 6, 9, 1, 0, 3}, 253877686U},
    {"18446744073709551617", {0x1.a0cdc9b6cf9f0p-4, 0x1.731a51dbd35d1p-1, 0x1.00be92f33db62p-2}, 1086742360022, 5, -2,
     6842379862622458409U, {8, 5, 0, 1, 3, 4, 7, 6, 2, 9}, 426304758U},
    {"12345678901234567890123", {0x1.43a8fefa3d194p-3, 0x1.f9011964cd43ap-1, 0x1.0f324ca632898p-3}, 435475049468, 5, -2,
     11838239015056221151U, {1, 0, 9, 8, 2, 7, 5, 4, 6, 3}, 359087946U},
};

TEST_CASE("python random: init_by_array seeding, random(), randrange, getrandbits and shuffle give python3's values") {
    for (const Pinned& p : pinned) {
        CAPTURE(p.seed);
        const auto key = seed_key(p.seed);
        REQUIRE(key.has_value());
        PythonRandom r(*key);
        for (const double x : p.random) CHECK(r.random() == x);
        CHECK(r.randrange((std::int64_t{1} << 40) + 12345).value == p.big);
        CHECK(r.randrange(10).value == p.small);
        CHECK(r.randrange(-5, 20, 3).value == p.stepped);
        CHECK(r.getrandbits(64) == p.bits64);
        std::vector<int> items(10);
        std::iota(items.begin(), items.end(), 0);
        r.shuffle(items);
        CHECK(items == std::vector<int>(std::begin(p.shuffled), std::end(p.shuffled)));
        CHECK(r.getrandbits(32) == p.after);
    }
}

TEST_CASE("python random: a seed's key is its magnitude in 32-bit words, least significant first") {
    CHECK(seed_key("0") == std::vector<std::uint32_t>{0});
    CHECK(seed_key("-0") == std::vector<std::uint32_t>{0});
    CHECK(seed_key("000") == std::vector<std::uint32_t>{0});
    CHECK(seed_key("4294967295") == std::vector<std::uint32_t>{0xffffffffU});
    CHECK(seed_key("4294967296") == std::vector<std::uint32_t>{0, 1});
    CHECK(seed_key("-18446744073709551617") == std::vector<std::uint32_t>{1, 0, 1});
    CHECK_FALSE(seed_key("").has_value());
    CHECK_FALSE(seed_key("-").has_value());
    CHECK_FALSE(seed_key("12a").has_value());
    CHECK_FALSE(seed_key("+3").has_value());
    CHECK_FALSE(seed_key("1.5").has_value());
    CHECK_FALSE(seed_key(std::string(max_seed_digits + 1, '9')).has_value());
    // from_int is the same seeding: -7 and 7 give one stream, as in CPython.
    PythonRandom a = PythonRandom::from_int(-7), b(*seed_key("7"));
    for (int i = 0; i < 700; ++i) REQUIRE(a.next_word() == b.next_word());
    PythonRandom lo = PythonRandom::from_int(INT64_MIN), lo_text(*seed_key("-9223372036854775808"));
    CHECK(lo.next_word() == lo_text.next_word());
}

TEST_CASE("python random: a run's tie-break key is that of abs(seed) * 2**64 + step") {
    CHECK(step_key(*seed_key("3"), 1) == std::vector<std::uint32_t>{1, 0, 3});
    CHECK(step_key(*seed_key("-3"), 0x100000002ULL) == std::vector<std::uint32_t>{2, 1, 3});
    CHECK(step_key(*seed_key("0"), 5) == std::vector<std::uint32_t>{5});
    CHECK(step_key(*seed_key("0"), 0) == std::vector<std::uint32_t>{0});
    CHECK(step_key(*seed_key("4294967296"), 7) == std::vector<std::uint32_t>{7, 0, 0, 1});
    // python3: random.Random(3 * 2**64 + 2).random() == 0.29891655850482735 (tests/governor/draw.scenario's step 2)
    PythonRandom r(step_key(*seed_key("3"), 2));
    CHECK(r.random() == 0.29891655850482735);
}

TEST_CASE("python random: randrange refuses an empty range and a zero step, as CPython's ValueError does") {
    PythonRandom r = PythonRandom::from_int(1);
    CHECK(r.randrange(0).error == PythonRandom::RangeError::empty);
    CHECK(r.randrange(-3).error == PythonRandom::RangeError::empty);
    CHECK(r.randrange(5, 5).error == PythonRandom::RangeError::empty);
    CHECK(r.randrange(5, 9, -1).error == PythonRandom::RangeError::empty);
    CHECK(r.randrange(9, 5, 2).error == PythonRandom::RangeError::empty);
    CHECK(r.randrange(0, 9, 0).error == PythonRandom::RangeError::zero_step);
    // The widest range (2^64 − 1 values) and a negative step draw inside their bounds.
    for (int i = 0; i < 100; ++i) {
        const auto d = r.randrange(9, -9, -4);
        REQUIRE(d.error == PythonRandom::RangeError::none);
        CHECK((d.value == 9 || d.value == 5 || d.value == 1 || d.value == -3 || d.value == -7));
        CHECK(r.randrange(INT64_MIN, INT64_MAX).error == PythonRandom::RangeError::none);
    }
}

}  // namespace
}  // namespace ethos::num
