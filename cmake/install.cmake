# `cmake --install`: both libraries, their headers, the CLI, the data the robots read, the
# example plugin, a CMake package (find_package(sprung) -> sprung::sprung, sprung::models)
# and pkg-config files (sprung.pc, sprung_models.pc).
include(CMakePackageConfigHelpers)
set(SPRUNG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sprung)

install(TARGETS sprung sprung_models EXPORT sprungTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS sprung_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET sprung_sweep_mpi)
  install(TARGETS sprung_sweep_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY include/sprung DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/sprung/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sprung)
install(DIRECTORY data/gait DESTINATION ${CMAKE_INSTALL_DATADIR}/sprung/data)
install(DIRECTORY examples/urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/sprung)
if(TARGET my_bsea)
  # the example user plugin: built-in plugins live inside libsprung; this one shows a .so
  install(TARGETS my_bsea LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sprung/plugins)
endif()

install(EXPORT sprungTargets NAMESPACE sprung:: DESTINATION ${SPRUNG_CMAKE_DIR})
configure_package_config_file(cmake/sprungConfig.cmake.in ${PROJECT_BINARY_DIR}/sprungConfig.cmake
                              INSTALL_DESTINATION ${SPRUNG_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sprungConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sprungConfig.cmake ${PROJECT_BINARY_DIR}/sprungConfigVersion.cmake
        DESTINATION ${SPRUNG_CMAKE_DIR})

# relocatable .pc files: the prefix is found from the .pc file's own folder
file(RELATIVE_PATH SPRUNG_PC_TO_PREFIX "/_p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/_p")
foreach(pc sprung sprung_models)
  configure_file(cmake/${pc}.pc.in ${PROJECT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
