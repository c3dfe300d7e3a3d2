# The API reference from the public headers' /// comments, with the guides as related pages:
# `cmake --build build --target docs` writes build/docs/html/index.html. docs/Doxyfile holds the
# settings; the file configured here includes it and points its input and output at this source
# and build tree.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  file(WRITE ${PROJECT_BINARY_DIR}/Doxyfile.sprung
       "@INCLUDE = ${PROJECT_SOURCE_DIR}/docs/Doxyfile\n"
       "PROJECT_NUMBER = ${PROJECT_VERSION}\n"
       "INPUT = ${PROJECT_SOURCE_DIR}/include/sprung ${PROJECT_SOURCE_DIR}/docs/index.md "
       "${PROJECT_SOURCE_DIR}/docs/guide ${PROJECT_SOURCE_DIR}/docs/sources.md ${PROJECT_SOURCE_DIR}/docs/biobiped1.md "
       "${PROJECT_SOURCE_DIR}/docs/standard_man.md ${PROJECT_SOURCE_DIR}/docs/validation.md "
       "${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CHANGELOG.md\n"
       "USE_MDFILE_AS_MAINPAGE = ${PROJECT_SOURCE_DIR}/docs/index.md\n"
       "INCLUDE_PATH = ${PROJECT_SOURCE_DIR}/include\n"
       "STRIP_FROM_PATH = ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}\n"
       "STRIP_FROM_INC_PATH = ${PROJECT_SOURCE_DIR}/include\n"
       "OUTPUT_DIRECTORY = ${PROJECT_BINARY_DIR}/docs\n")
  add_custom_target(docs
    COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile.sprung
    COMMAND ${CMAKE_COMMAND} -E echo "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "doxygen: the API reference from include/sprung"
    VERBATIM)
  message(STATUS "Doxygen ${DOXYGEN_VERSION} found: `cmake --build build --target docs` writes the API reference")
else()
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo "doxygen not found: install it (Debian package doxygen; scripts/deps installs everything) and re-run cmake"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
  message(STATUS "Doxygen not found (Debian package doxygen): the `docs` target (API reference) only says so")
endif()
