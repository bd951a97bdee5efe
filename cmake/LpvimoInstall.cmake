# install(EXPORT ...) + lpvimoConfig.cmake + version file.
include(CMakePackageConfigHelpers)
set(LPVIMO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lpvimo)

install(TARGETS lpvimo EXPORT lpvimoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/lpvimo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/lpvimo/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpvimo)
install(EXPORT lpvimoTargets NAMESPACE lpvimo:: DESTINATION ${LPVIMO_CMAKE_DIR})
# The config presets (configs/*.yaml), found by consumers through lpvimo_PRESETS_DIR.
set(LPVIMO_PRESETS_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/lpvimo/configs)
install(DIRECTORY configs/ DESTINATION ${LPVIMO_PRESETS_INSTALL_DIR} FILES_MATCHING PATTERN "*.yaml")

configure_package_config_file(cmake/lpvimoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lpvimoConfig.cmake
  INSTALL_DESTINATION ${LPVIMO_CMAKE_DIR}
  PATH_VARS LPVIMO_PRESETS_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lpvimoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lpvimoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lpvimoConfigVersion.cmake
        DESTINATION ${LPVIMO_CMAKE_DIR})
