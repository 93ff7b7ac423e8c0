# What docs/api.md shows an embedder, built and run as a test so that the page cannot go stale.
add_executable(embed_example embed.cpp)
target_link_libraries(embed_example PRIVATE ethos_api)
if(ETHOS_BUILD_TESTS)
  add_test(NAME "examples: docs/api.md's embedding example decides and explains" COMMAND embed_example
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties("examples: docs/api.md's embedding example decides and explains" PROPERTIES PASS_REGULAR_EXPRESSION
    "^record_and_call_careworker: The action record_and_call_careworker breaks no rule, and experts accept it in the most similar situations \\(cases 59, 52, 60\\), so the action is acceptable\\.\n$")
endif()
