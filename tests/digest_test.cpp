// SHA-256 against the test vectors of FIPS 180-4 (and NIST's), across block boundaries.
#include <doctest/doctest.h>

#include <string>

#include "grammar/digest.hpp"

TEST_CASE("digest: SHA-256 of the FIPS 180-4 examples") {
    using ethos::sha256_hex;
    CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("digest: bytes added in pieces give the digest of the whole, and framed pieces cannot run together") {
    const std::string text(200, 'x');
    ethos::Sha256 pieces;
    for (std::size_t i = 0; i < text.size(); i += 7) pieces.add(std::string_view(text).substr(i, 7));
    CHECK(pieces.hex() == ethos::sha256_hex(text));
    CHECK(ethos::Sha256().add_framed("ab").add_framed("c").hex() != ethos::Sha256().add_framed("a").add_framed("bc").hex());
}
