# What `cmake --install` puts where (GNUInstallDirs):
#   lib/libethos.a, include/ethos/*.hpp             the library and its public headers
#   lib/cmake/ethos/                                 find_package(ethos CONFIG): ethos::engine
#   lib/pkgconfig/ethos.pc                           pkg-config --cflags --libs ethos
#   bin/ethos                                        the command line
#   share/man/man1/ethos.1, ethos-COMMAND.1          the manual pages (cli/manual.hpp)
#   share/doc/ethos/*.md                             the documentation (docs/)
#   share/ethos/                                     the shipped project: ethos.toml, the standard
#                                                    library, the medication domain, the facility
#                                                    policy, its case base, scenarios and goldens,
#                                                    and the template of `ethos init` (share.cmake)
# Everything is relative to the prefix: an installed tree can be moved as a whole.
include(CMakePackageConfigHelpers)

set(ETHOS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ethos)
set(ETHOS_DATA_DIR ${CMAKE_INSTALL_DATADIR}/ethos)

install(TARGETS ethos_library EXPORT ethosTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ethos DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ethosTargets NAMESPACE ethos:: DESTINATION ${ETHOS_CMAKE_DIR})
configure_package_config_file(cmake/ethosConfig.cmake.in ${PROJECT_BINARY_DIR}/ethosConfig.cmake
                              INSTALL_DESTINATION ${ETHOS_CMAKE_DIR} PATH_VARS ETHOS_DATA_DIR)
# 0.x: a minor version may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ethosConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ethosConfig.cmake ${PROJECT_BINARY_DIR}/ethosConfigVersion.cmake
        DESTINATION ${ETHOS_CMAKE_DIR})

# pkg-config: the prefix is found from the .pc file's own place, so that it too moves with the tree.
set(ETHOS_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH ETHOS_PC_TO_PREFIX ${CMAKE_INSTALL_PREFIX}/${ETHOS_PKGCONFIG_DIR} ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" ETHOS_PC_TO_PREFIX "${ETHOS_PC_TO_PREFIX}")
configure_file(cmake/ethos.pc.in ${PROJECT_BINARY_DIR}/ethos.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ethos.pc DESTINATION ${ETHOS_PKGCONFIG_DIR})

if(ETHOS_BUILD_CLI)
  install(TARGETS ethos RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_BINARY_DIR}/share/man/man1 DESTINATION ${CMAKE_INSTALL_MANDIR})
endif()
# Beside share/ethos, where `ethos --doc-dir` finds it (cli/project.cpp).
install(FILES ${ETHOS_DOC_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ethos)
# The lists are cmake/share.cmake's, which the build tree's share/ethos links to.
install(FILES ${ETHOS_SHARE_FILES} DESTINATION ${ETHOS_DATA_DIR})
install(DIRECTORY ${ETHOS_SHARE_DIRS} DESTINATION ${ETHOS_DATA_DIR})
install(DIRECTORY ${ETHOS_SHARE_GOLDEN} DESTINATION ${ETHOS_DATA_DIR}/tests)
