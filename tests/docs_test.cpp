// The code the documentation shows is the code that is built and tested.
#include <doctest/doctest.h>

#include "golden.hpp"

namespace ethos::test {

TEST_CASE("docs: docs/api.md shows examples/embed/embed.cpp exactly as it is built and run") {
    const std::string page = read_file(source_dir() / "docs" / "api.md");
    const std::string code = read_file(source_dir() / "examples" / "embed" / "embed.cpp");
    REQUIRE(!code.empty());
    CHECK_MESSAGE(page.find("```cpp\n" + code + "```\n") != std::string::npos,
                  "docs/api.md's first example differs from examples/embed/embed.cpp");
}

TEST_CASE("docs: docs/serve.md shows examples/serve/client.py exactly as it is run") {
    const std::string page = read_file(source_dir() / "docs" / "serve.md");
    const std::string code = read_file(source_dir() / "examples" / "serve" / "client.py");
    REQUIRE(!code.empty());
    CHECK_MESSAGE(page.find("```python\n" + code + "```\n") != std::string::npos, "docs/serve.md's client differs from examples/serve/client.py");
}

}  // namespace ethos::test
