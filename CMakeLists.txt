cmake_minimum_required(VERSION 3.22)
project(sprung VERSION 0.4.0 LANGUAGES C CXX)
# The shared libraries' soname numbers, one per library. Bump one whenever a public struct that
# callers allocate or read by field changes layout in that library's headers: SPRUNG_SOVERSION for
# libsprung (include/sprung/*.h: sprModel, sprData, sprEnergy, the spec's definitions, ...),
# SPRUNG_MODELS_SOVERSION for libsprung_models (include/sprung/analysis/ and robots/: the analyzers'
# and robots' parameters, options and results). tests/test_abi.c fails when a recorded layout
# fingerprint and its number disagree. The plugin tables are versioned on their own
# (SPR_PLUGIN_ABI and the table's struct_size), so a plugin built against an older plugin.h keeps
# loading.
set(SPRUNG_SOVERSION 7)
set(SPRUNG_MODELS_SOVERSION 6)

# Layers, each a folder, and the libraries they make:
#   libsprung         engine/          the core: spec -> model -> data, step, integrators, backends,
#                                      rigid-body algorithms
#                     engine/io/       files: URDF, meshes, traces, units
#                     contact/         ground and shape contact (ODE's collision library), terrain
#                     actuators/       the built-in actuator plugins (plugin.h only)
#   libsprung_models  analysis/        metrics and plots for any model (drop analyzer, gaits, plots)
#                     robots/          the source documents' robots, built on the public headers only
#   sprung (the CLI)  cli/             commands and shared option handling
#                     studies/         the four paper studies, their commands and findings
# libsprung knows no robot, paper or study; libsprung_models uses only libsprung's public headers.

option(SPRUNG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPRUNG_TSAN "Build with ThreadSanitizer (the thread tests)" OFF)
option(SPRUNG_FUZZ "Build the libFuzzer targets (tests/fuzz/; needs clang)" OFF)
option(SPRUNG_WERROR "Treat the project's own warnings as errors (-Werror; CI turns it on)" OFF)
option(SPRUNG_BUILD_TESTS "Build the cmocka test suites" ${PROJECT_IS_TOP_LEVEL})
option(SPRUNG_LONG_TESTS "Also register the tests that take minutes each (seed001 on both backends)" OFF)
option(SPRUNG_BUILD_BENCH "Build the benchmarks (needs MuJoCo for the comparisons)" ${PROJECT_IS_TOP_LEVEL})

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
include(GNUInstallDirs)
# installed programs find the libraries beside them ($ORIGIN/../lib), wherever the prefix is
file(RELATIVE_PATH _rel_libdir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_rel_libdir}")

find_package(PkgConfig REQUIRED)
# Bullet in double precision only: its float build has a different ABI for btMultiBody
pkg_check_modules(BULLET IMPORTED_TARGET bullet-float64)
if(NOT BULLET_FOUND)
  message(FATAL_ERROR "sprung needs Bullet built in double precision (pkg-config bullet-float64): "
                      "install the Debian package libbullet-dev (scripts/deps installs everything)")
endif()
# ODE's collision library finds contacts for shaped geoms and terrain (contact/collision.c); its
# dynamics is never used
pkg_check_modules(ODE IMPORTED_TARGET ode)
if(NOT ODE_FOUND)
  message(FATAL_ERROR "sprung needs ODE's collision library (pkg-config ode): install libode-dev")
endif()
message(STATUS "ODE ${ODE_VERSION} found: contact geometry and terrain (its collision library only)")
pkg_check_modules(LIBXML2 IMPORTED_TARGET libxml-2.0)
if(NOT LIBXML2_FOUND)
  message(FATAL_ERROR "sprung needs libxml2 for URDF (pkg-config libxml-2.0): install libxml2-dev")
endif()
pkg_check_modules(ASSIMP IMPORTED_TARGET assimp)
if(NOT ASSIMP_FOUND)
  message(FATAL_ERROR "sprung needs assimp for URDF meshes (pkg-config assimp): install libassimp-dev")
endif()

# SUNDIALS 6.x (Debian libsundials-dev), for the adaptive integrators (engine/integrate_sundials.c):
# ARKODE's explicit Runge-Kutta and CVODE's BDF. Found by its libraries and headers: Debian's
# CMake package names MPI and hypre components that are not installed.
set(SPRUNG_SUNDIALS_LIBRARIES "")
foreach(_sun nvecserial sunmatrixdense sunlinsoldense arkode cvode)
  find_library(SPRUNG_SUNDIALS_${_sun} NAMES sundials_${_sun})
  if(NOT SPRUNG_SUNDIALS_${_sun})
    message(FATAL_ERROR "sprung needs SUNDIALS (library sundials_${_sun} not found): install the Debian package "
                        "libsundials-dev (scripts/deps installs everything)")
  endif()
  list(APPEND SPRUNG_SUNDIALS_LIBRARIES ${SPRUNG_SUNDIALS_${_sun}})
endforeach()
find_path(SPRUNG_SUNDIALS_INCLUDE_DIR arkode/arkode_erkstep.h)
find_path(_sun_cvode_include cvode/cvode.h)
if(NOT SPRUNG_SUNDIALS_INCLUDE_DIR OR NOT _sun_cvode_include)
  message(FATAL_ERROR "sprung needs the SUNDIALS headers (arkode/arkode_erkstep.h, cvode/cvode.h): install libsundials-dev")
endif()
file(STRINGS ${SPRUNG_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h _sun_ver REGEX "define SUNDIALS_VERSION ")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" SPRUNG_SUNDIALS_VERSION "${_sun_ver}")
if(SPRUNG_SUNDIALS_VERSION VERSION_LESS 6.0 OR NOT SPRUNG_SUNDIALS_VERSION VERSION_LESS 7.0)
  message(FATAL_ERROR "sprung needs SUNDIALS 6.x (found '${SPRUNG_SUNDIALS_VERSION}'): install libsundials-dev of Debian 12")
endif()
message(STATUS "SUNDIALS ${SPRUNG_SUNDIALS_VERSION} found: adaptive integrators dopri5 (ARKODE) and bdf (CVODE)")

# MuJoCo, for the comparison benchmarks (bench/) and the MJCF-export test only: never linked
# into sprung. Debian's CMake config names an include folder that is not installed
# (libqhull_r), so its target is not used as is: an interface target takes its library.
set(SPRUNG_HAVE_MUJOCO OFF)
find_package(mujoco CONFIG QUIET)
find_path(SPRUNG_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(mujoco_FOUND AND SPRUNG_MUJOCO_INCLUDE_DIR)
  get_target_property(_mj_configs mujoco::mujoco IMPORTED_CONFIGURATIONS)
  list(GET _mj_configs 0 _mj_config)
  get_target_property(SPRUNG_MUJOCO_LIBRARY mujoco::mujoco IMPORTED_LOCATION_${_mj_config})
else()
  pkg_check_modules(MUJOCO QUIET mujoco)
  if(MUJOCO_FOUND)
    find_library(SPRUNG_MUJOCO_LIBRARY NAMES mujoco HINTS ${MUJOCO_LIBRARY_DIRS})
    find_path(SPRUNG_MUJOCO_INCLUDE_DIR mujoco/mujoco.h HINTS ${MUJOCO_INCLUDE_DIRS})
  endif()
endif()
if(SPRUNG_MUJOCO_LIBRARY AND SPRUNG_MUJOCO_INCLUDE_DIR)
  set(SPRUNG_HAVE_MUJOCO ON)
  add_library(sprung_mujoco INTERFACE)
  target_include_directories(sprung_mujoco SYSTEM INTERFACE ${SPRUNG_MUJOCO_INCLUDE_DIR})
  target_link_libraries(sprung_mujoco INTERFACE ${SPRUNG_MUJOCO_LIBRARY})
  message(STATUS "MuJoCo found (${SPRUNG_MUJOCO_LIBRARY}): building the comparison benchmarks")
else()
  message(STATUS "MuJoCo not found: the comparison benchmarks and the MJCF-export test are skipped")
endif()

# warnings, determinism (no fused multiply-add contraction), sanitizers
set(SPRUNG_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
set(SPRUNG_C_FLAGS ${SPRUNG_WARNINGS} -Wmissing-prototypes -ffp-contract=off)
set(SPRUNG_CXX_FLAGS ${SPRUNG_WARNINGS} -ffp-contract=off)
if(SPRUNG_WERROR)
  # the project's own targets only (they take SPRUNG_C_FLAGS / SPRUNG_CXX_FLAGS), not the system
  # libraries' headers or CMake's checks
  list(APPEND SPRUNG_C_FLAGS -Werror)
  list(APPEND SPRUNG_CXX_FLAGS -Werror)
endif()
if(SPRUNG_SANITIZE)
  # float-cast-overflow: a double too large for its integer type (e.g. a step count) is caught too
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(SPRUNG_FUZZ)
  # coverage for libFuzzer in every object, the sanitizers it runs under (tests/fuzz/)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
if(SPRUNG_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# the version header (one source for the version: project() above)
configure_file(include/sprung/version.h.in ${PROJECT_BINARY_DIR}/include/sprung/version.h @ONLY)

# ================================================================ layer 1: libsprung
file(GLOB SPRUNG_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.c engine/*.cpp engine/io/*.c contact/*.c contact/*.cpp actuators/*.c)
# one set of objects for the shared library (the product) and a static one (white-box tests
# reach the engine's internal symbols through it)
add_library(sprung_obj OBJECT ${SPRUNG_ENGINE_SOURCES})
target_include_directories(sprung_obj
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/engine/io ${PROJECT_SOURCE_DIR}/contact)
target_compile_definitions(sprung_obj PRIVATE _DEFAULT_SOURCE SPRUNG_BUILDING)
target_compile_options(sprung_obj PRIVATE $<$<COMPILE_LANGUAGE:C>:${SPRUNG_C_FLAGS}> $<$<COMPILE_LANGUAGE:CXX>:${SPRUNG_CXX_FLAGS}>)
target_include_directories(sprung_obj SYSTEM PRIVATE ${SPRUNG_SUNDIALS_INCLUDE_DIR})
target_link_libraries(sprung_obj PRIVATE PkgConfig::BULLET PkgConfig::LIBXML2 PkgConfig::ASSIMP PkgConfig::ODE)
set_target_properties(sprung_obj PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden)

add_library(sprung SHARED $<TARGET_OBJECTS:sprung_obj>)
add_library(sprung::sprung ALIAS sprung)
target_include_directories(sprung PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sprung PRIVATE PkgConfig::BULLET PkgConfig::LIBXML2 PkgConfig::ASSIMP PkgConfig::ODE ${SPRUNG_SUNDIALS_LIBRARIES} ${CMAKE_DL_LIBS} PUBLIC m Threads::Threads)
set_target_properties(sprung PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${SPRUNG_SOVERSION}
                                        EXPORT_NAME sprung)

add_library(sprung_static STATIC $<TARGET_OBJECTS:sprung_obj>)
target_include_directories(sprung_static PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include
                                                ${PROJECT_SOURCE_DIR}/engine ${PROJECT_SOURCE_DIR}/engine/io
                                                ${PROJECT_SOURCE_DIR}/contact)
target_link_libraries(sprung_static PUBLIC PkgConfig::BULLET PkgConfig::LIBXML2 PkgConfig::ASSIMP PkgConfig::ODE ${SPRUNG_SUNDIALS_LIBRARIES} ${CMAKE_DL_LIBS} m Threads::Threads)

set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

# ================================================================ the JSON writer
# One writer for every JSON text of libsprung_models and the CLI (json/json_out.h), built on
# libcjson: private objects compiled into both, neither installed nor exported
pkg_check_modules(CJSON IMPORTED_TARGET libcjson)
if(NOT CJSON_FOUND)
  message(FATAL_ERROR "sprung's JSON output (libsprung_models and the CLI) needs libcjson (pkg-config libcjson): "
                      "install the Debian package libcjson-dev (scripts/deps installs everything)")
endif()
add_library(sprung_json OBJECT json/json_out.c)
target_include_directories(sprung_json PUBLIC ${PROJECT_SOURCE_DIR}/json)
target_compile_options(sprung_json PRIVATE ${SPRUNG_C_FLAGS})
target_link_libraries(sprung_json PUBLIC PkgConfig::CJSON)
set_target_properties(sprung_json PROPERTIES C_VISIBILITY_PRESET hidden)

# ================================================================ layer 2: libsprung_models
include(cmake/models.cmake)

# ================================================================ the command-line tool
# `sprung sweep` keeps its results in SQLite and reads its spec with libcjson
pkg_check_modules(SQLITE3 IMPORTED_TARGET sqlite3)
if(NOT SQLITE3_FOUND)
  message(FATAL_ERROR "the sprung CLI's sweeps need SQLite (pkg-config sqlite3): "
                      "install libsqlite3-dev (scripts/deps installs everything)")
endif()
file(GLOB SPRUNG_CLI_SOURCES CONFIGURE_DEPENDS cli/*.c studies/*.c)
# the animated view's page (cli/view_template.html), compiled in by cli/view.c
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/cli/view_template.inc
  COMMAND ${CMAKE_COMMAND} -DIN=${PROJECT_SOURCE_DIR}/cli/view_template.html
          -DOUT=${PROJECT_BINARY_DIR}/cli/view_template.inc -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/cli/view_template.html ${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
add_custom_target(sprung_view_template DEPENDS ${PROJECT_BINARY_DIR}/cli/view_template.inc)
add_executable(sprung_cli ${SPRUNG_CLI_SOURCES})
add_dependencies(sprung_cli sprung_view_template)
set_target_properties(sprung_cli PROPERTIES OUTPUT_NAME sprung)
target_include_directories(sprung_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/studies ${PROJECT_BINARY_DIR}/cli)
target_compile_definitions(sprung_cli PRIVATE _DEFAULT_SOURCE)
target_compile_options(sprung_cli PRIVATE ${SPRUNG_C_FLAGS})
target_link_libraries(sprung_cli PRIVATE sprung_json sprung_models sprung PkgConfig::SQLITE3 PkgConfig::CJSON Threads::Threads)

# `mpirun -n N sprung sweep SPEC`: the CLI hands over to this driver (so that the CLI itself
# does not load Open MPI on every run)
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  add_executable(sprung_sweep_mpi cli/mpi/sweep_mpi.c cli/sweep.c)
  set_target_properties(sprung_sweep_mpi PROPERTIES OUTPUT_NAME sprung-sweep-mpi)
  target_include_directories(sprung_sweep_mpi PRIVATE ${PROJECT_SOURCE_DIR}/cli)
  target_compile_definitions(sprung_sweep_mpi PRIVATE _DEFAULT_SOURCE)
  target_compile_options(sprung_sweep_mpi PRIVATE ${SPRUNG_C_FLAGS})
  target_link_libraries(sprung_sweep_mpi PRIVATE sprung_json sprung MPI::MPI_C PkgConfig::SQLITE3 PkgConfig::CJSON Threads::Threads)
  set(SPRUNG_HAVE_MPI ON)
  message(STATUS "Open MPI found: building sprung-sweep-mpi (mpirun -n N sprung sweep SPEC)")
else()
  set(SPRUNG_HAVE_MPI OFF)
  message(STATUS "MPI not found (Debian libopenmpi-dev): `sprung sweep` runs on threads only")
endif()

# ================================================================ the Python package
option(SPRUNG_BUILD_PYTHON "Build the Python package (needs Python 3 with cffi and numpy)" ON)
set(SPRUNG_HAVE_PYTHON OFF)
if(SPRUNG_BUILD_PYTHON AND NOT SPRUNG_SANITIZE AND NOT SPRUNG_TSAN)
  add_subdirectory(python)
endif()

# ================================================================ the API reference (doxygen)
include(cmake/docs.cmake)

include(CTest)
if(SPRUNG_BUILD_TESTS AND BUILD_TESTING)
  # sprung_test_policy(): labels (exactly one of unit and slow) and the sanitizers' longer
  # timeouts, called at the end of each folder's CMakeLists.txt
  include(cmake/test_policy.cmake)
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(SPRUNG_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SPRUNG_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# ================================================================ install and package
include(cmake/install.cmake)
