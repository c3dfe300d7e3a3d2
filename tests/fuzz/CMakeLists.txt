# libFuzzer targets (SPRUNG_FUZZ=ON, clang only): the URDF parser, the terrain file and the command line's option
# parsers. scripts/fuzz builds and runs them for a bounded time; their crashes become regression
# inputs in tests/hostile/corpus/, replayed by the normal test test_corpus.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPRUNG_FUZZ needs clang (libFuzzer): configure with CC=clang-14 CXX=clang++-14 "
                      "(Debian packages clang-14 and libfuzzer-14-dev)")
endif()
set(SPRUNG_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all -g)

add_executable(fuzz_urdf fuzz_urdf.c)
target_compile_options(fuzz_urdf PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_options(fuzz_urdf PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_libraries(fuzz_urdf PRIVATE sprung_static)

add_executable(fuzz_mesh fuzz_mesh.c)
target_compile_options(fuzz_mesh PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_options(fuzz_mesh PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_libraries(fuzz_mesh PRIVATE sprung_static)

# the CLI's sources without its main()
file(GLOB _cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c ${PROJECT_SOURCE_DIR}/studies/*.c)
list(REMOVE_ITEM _cli_sources ${PROJECT_SOURCE_DIR}/cli/main.c)
add_executable(fuzz_cli fuzz_cli.c ${_cli_sources})
add_dependencies(fuzz_cli sprung_view_template) # cli/view_template.inc, compiled into view.c
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/studies ${PROJECT_SOURCE_DIR}/json
                                            ${PROJECT_BINARY_DIR}/cli)
target_compile_definitions(fuzz_cli PRIVATE _DEFAULT_SOURCE)
target_compile_options(fuzz_cli PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_options(fuzz_cli PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_libraries(fuzz_cli PRIVATE sprung_models_static sprung_static PkgConfig::SQLITE3 PkgConfig::CJSON Threads::Threads)

# the sweep spec parser (cli/sweep.c without running anything): seeds in tests/fuzz/sweep_seeds/
add_executable(fuzz_sweep_spec fuzz_sweep_spec.c ${PROJECT_SOURCE_DIR}/cli/sweep.c)
target_include_directories(fuzz_sweep_spec PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/json)
target_compile_definitions(fuzz_sweep_spec PRIVATE _DEFAULT_SOURCE)
target_compile_options(fuzz_sweep_spec PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_options(fuzz_sweep_spec PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_libraries(fuzz_sweep_spec PRIVATE sprung_json sprung_static PkgConfig::SQLITE3 PkgConfig::CJSON Threads::Threads)

# the terrain file and the height-field CSV reader (seeds: tests/fuzz/terrain_seeds/)
add_executable(fuzz_terrain fuzz_terrain.c)
target_compile_options(fuzz_terrain PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_options(fuzz_terrain PRIVATE ${SPRUNG_FUZZ_FLAGS})
target_link_libraries(fuzz_terrain PRIVATE sprung_static)
