// The public API's test suite (include/ethos/): doctest's main, failing on a filter that matches nothing.
#include "tests/support/doctest_main.hpp"
