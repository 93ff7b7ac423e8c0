// The engine's test suite: doctest's main, failing on a filter that matches nothing.
#include "tests/support/doctest_main.hpp"
