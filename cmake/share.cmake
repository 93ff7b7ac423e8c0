# share/ethos (docs/projects.md): the shipped project (its ethos.toml, the standard library, the
# medication domain and policies, the scenarios and their goldens) and the facility template that
# `ethos init` writes. cmake/install.cmake installs these. The source tree has the same layout, so
# the build tree's share/ethos is a link to it: build/ethos finds its data beside itself as an
# installed bin/ethos finds ../share/ethos (cli/project.cpp), and `ethos init` works before
# installing.
set(ETHOS_SHARE_FILES ethos.toml)
set(ETHOS_SHARE_DIRS stdlib policies scenarios templates)
set(ETHOS_SHARE_GOLDEN tests/golden)

file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/ethos)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/share/ethos SYMBOLIC)
endif()
# The documentation, installed in share/doc/ethos beside share/ethos (`ethos --doc-dir`); the build
# tree's links to docs/. The manual pages are written into share/man/man1 (cli/CMakeLists.txt).
file(GLOB ETHOS_DOC_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/doc)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/doc/ethos)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/docs ${PROJECT_BINARY_DIR}/share/doc/ethos SYMBOLIC)
endif()
