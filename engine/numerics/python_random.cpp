// CPython's random.Random (python_random.hpp), written from the definitions: MT19937 and its
// init_genrand/init_by_array seeding as the Mersenne Twister paper and its reference code define
// them, and the module's algorithms as CPython documents them.
#include "engine/numerics/python_random.hpp"

#include <algorithm>
#include <bit>

namespace ethos::num {
namespace {

constexpr std::size_t m = 397;
constexpr std::uint32_t matrix_a = 0x9908b0dfU;
constexpr std::uint32_t upper_mask = 0x80000000U;
constexpr std::uint32_t lower_mask = 0x7fffffffU;

}  // namespace

std::optional<std::vector<std::uint32_t>> seed_key(std::string_view decimal) {
    if (!decimal.empty() && decimal.front() == '-') decimal.remove_prefix(1);
    if (decimal.empty() || decimal.size() > max_seed_digits) return std::nullopt;
    std::vector<std::uint32_t> words;   // the magnitude, least significant word first
    for (const char ch : decimal) {
        if (ch < '0' || ch > '9') return std::nullopt;
        std::uint64_t carry = static_cast<std::uint64_t>(ch - '0');
        for (std::uint32_t& w : words) {
            const std::uint64_t t = std::uint64_t{w} * 10U + carry;
            w = static_cast<std::uint32_t>(t & 0xffffffffU);
            carry = t >> 32;
        }
        if (carry != 0) words.push_back(static_cast<std::uint32_t>(carry));
    }
    if (words.empty()) words.push_back(0);
    return words;
}

std::string seed_expected() {
    std::string text = "expected an integer seed (decimal digits, optionally after `-`, at most ";
    text += std::to_string(max_seed_digits);
    text += " of them)";
    return text;
}

std::vector<std::uint32_t> step_key(std::span<const std::uint32_t> key, std::uint64_t low) {
    std::vector<std::uint32_t> words{static_cast<std::uint32_t>(low & 0xffffffffU), static_cast<std::uint32_t>(low >> 32)};
    words.insert(words.end(), key.begin(), key.end());
    while (words.size() > 1 && words.back() == 0) words.pop_back();
    return words;
}

void PythonRandom::init_genrand(std::uint32_t s) {
    mt_[0] = s;
    for (std::size_t i = 1; i < n_; ++i)
        mt_[i] = 1812433253U * (mt_[i - 1] ^ (mt_[i - 1] >> 30)) + static_cast<std::uint32_t>(i);
    index_ = n_;
}

PythonRandom::PythonRandom(std::span<const std::uint32_t> key) {
    static constexpr std::uint32_t zero[1] = {0};
    if (key.empty()) key = zero;
    init_genrand(19650218U);
    std::size_t i = 1, j = 0;
    for (std::size_t k = std::max(n_, key.size()); k > 0; --k) {
        mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1664525U)) + key[j] + static_cast<std::uint32_t>(j);
        ++i;
        ++j;
        if (i >= n_) {
            mt_[0] = mt_[n_ - 1];
            i = 1;
        }
        if (j >= key.size()) j = 0;
    }
    for (std::size_t k = n_ - 1; k > 0; --k) {
        mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1566083941U)) - static_cast<std::uint32_t>(i);
        ++i;
        if (i >= n_) {
            mt_[0] = mt_[n_ - 1];
            i = 1;
        }
    }
    mt_[0] = 0x80000000U;   // the most significant bit set: the state is never all zero
    index_ = n_;
}

PythonRandom PythonRandom::from_int(std::int64_t seed) {
    // |seed| without overflow for INT64_MIN.
    const std::uint64_t mag = seed < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(seed) : static_cast<std::uint64_t>(seed);
    std::vector<std::uint32_t> key{static_cast<std::uint32_t>(mag & 0xffffffffU)};
    if ((mag >> 32) != 0) key.push_back(static_cast<std::uint32_t>(mag >> 32));
    return PythonRandom(key);
}

void PythonRandom::refill() {
    const auto twist = [](std::uint32_t a, std::uint32_t b, std::uint32_t far) {
        const std::uint32_t y = (a & upper_mask) | (b & lower_mask);
        return far ^ (y >> 1) ^ ((y & 1U) != 0 ? matrix_a : 0U);
    };
    std::size_t kk = 0;
    for (; kk < n_ - m; ++kk) mt_[kk] = twist(mt_[kk], mt_[kk + 1], mt_[kk + m]);
    for (; kk < n_ - 1; ++kk) mt_[kk] = twist(mt_[kk], mt_[kk + 1], mt_[kk + m - n_]);
    mt_[n_ - 1] = twist(mt_[n_ - 1], mt_[0], mt_[m - 1]);
    index_ = 0;
}

std::uint32_t PythonRandom::next_word() {
    if (index_ >= n_) refill();
    std::uint32_t y = mt_[index_++];
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680U;
    y ^= (y << 15) & 0xefc60000U;
    y ^= y >> 18;
    return y;
}

double PythonRandom::random() {
    const std::uint32_t a = next_word() >> 5, b = next_word() >> 6;   // 27 and 26 bits
    return (a * 67108864.0 + b) * (1.0 / 9007199254740992.0);
}

std::uint64_t PythonRandom::getrandbits(unsigned k) {
    if (k == 0) return 0;
    if (k <= 32) return next_word() >> (32 - k);
    const std::uint64_t low = next_word();           // the first word is the least significant
    const std::uint64_t high = next_word() >> (64 - std::min(k, 64U));
    return low | (high << 32);
}

std::uint64_t PythonRandom::randbelow(std::uint64_t n) {
    if (n == 0) return 0;
    const auto k = static_cast<unsigned>(std::bit_width(n));
    std::uint64_t r = getrandbits(k);
    while (r >= n) r = getrandbits(k);
    return r;
}

PythonRandom::Drawn PythonRandom::randrange(std::int64_t stop) {
    if (stop <= 0) return {.error = RangeError::empty};
    return {.value = static_cast<std::int64_t>(randbelow(static_cast<std::uint64_t>(stop)))};
}

PythonRandom::Drawn PythonRandom::randrange(std::int64_t start, std::int64_t stop, std::int64_t step) {
    // Widths and counts in unsigned 64-bit arithmetic: stop − start may exceed INT64_MAX.
    const auto ustart = static_cast<std::uint64_t>(start), ustop = static_cast<std::uint64_t>(stop);
    if (step == 0) return {.error = RangeError::zero_step};
    std::uint64_t count = 0;
    if (step > 0) {
        if (stop <= start) return {.error = RangeError::empty};
        count = (ustop - ustart - 1) / static_cast<std::uint64_t>(step) + 1;
    } else {
        if (stop >= start) return {.error = RangeError::empty};
        count = (ustart - ustop - 1) / (std::uint64_t{0} - static_cast<std::uint64_t>(step)) + 1;
    }
    // start + step·r lies in [min(start, stop), max(start, stop)]: modular arithmetic gives it exactly.
    const std::uint64_t r = randbelow(count);
    return {.value = static_cast<std::int64_t>(ustart + static_cast<std::uint64_t>(step) * r)};
}

}  // namespace ethos::num
