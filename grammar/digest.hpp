// SHA-256 (FIPS 180-4): what names a loaded policy's exact text and case base (Policy::digest),
// so that a server's answers say which policy produced them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace ethos {

class Sha256 {
public:
    Sha256();
    Sha256& add(std::string_view bytes);
    // A piece that cannot run into the next: its length, then its bytes.
    Sha256& add_framed(std::string_view bytes);
    // The digest as 64 lowercase hex digits; the object is spent afterwards.
    std::string hex();

private:
    void block(const unsigned char* p);
    std::array<std::uint32_t, 8> h_;
    std::array<unsigned char, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;   // bytes added
};

inline std::string sha256_hex(std::string_view bytes) { return Sha256().add(bytes).hex(); }

}  // namespace ethos
