# `ethos serve`'s transports over the public API (ethos/service.hpp): Boost.Asio, header-only.
# Not part of libethos.a, so that an embedder of the governor does not link a network stack.
find_package(Threads REQUIRED)
add_library(ethos_server OBJECT server.cpp decision_log.cpp)
target_link_libraries(ethos_server PUBLIC ethos_library ethos_build_tree Boost::headers Threads::Threads PRIVATE fmt::fmt)
