# sprung tests: one cmocka executable per module, plus validation and regression suites.
# Labels: every test has exactly one of
#   unit   the fast gate: `ctest -L unit -j2` (about a minute of CPU time; keep it under two
#          minutes on two cores)
#   slow   studies, sweeps, the installed package, the browser, long validation
# (cmake/test_policy.cmake stops the configure otherwise) and its kinds: validation (physics
# against closed forms, independent computations or published numbers), regression (sprung's own
# output: golden files, measured values with margins round-off cannot cross, bit-identity),
# cli (the command-line tool), python, hostile, threads, example, browser, package, bench.
# A test file's labels are on its first line: /* labels: unit;validation */
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# A suite that uses only the public API links the shared libraries, so the product itself is
# tested: libsprung_models (and through it libsprung) if it includes a sprung/robots/ header,
# else libsprung alone. Only white-box suites (they include engine/internal.h or call spr__
# functions) link the static libraries, which expose the engine's internal symbols.
function(sprung_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
  target_compile_definitions(${name} PRIVATE _DEFAULT_SOURCE SPRUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SPRUNG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(text "")
  foreach(src ${T_SOURCES})
    file(READ ${src} t)
    string(APPEND text "${t}")
  endforeach()
  if(text MATCHES "#include \"internal\\.h\"|spr__[a-z]")
    target_link_libraries(${name} PRIVATE sprung_models_static sprung_static)
  elseif(text MATCHES "#include \"sprung/(analysis|robots)/")
    target_link_libraries(${name} PRIVATE sprung_models sprung)
  else()
    target_link_libraries(${name} PRIVATE sprung)
  endif()
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT})
endfunction()

file(GLOB SPRUNG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${SPRUNG_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  # a file's label is given on its first line: /* labels: unit;validation */
  # (file(READ), not file(STRINGS): the latter splits the line at the ';' between labels)
  file(READ ${src} first LIMIT 200)
  string(REGEX MATCH "^/\\* labels: ([a-z;]+)" _ "${first}")
  set(labels ${CMAKE_MATCH_1})
  if(NOT labels)
    message(FATAL_ERROR "${src}: no labels on the first line (/* labels: unit;validation */)")
  endif()
  sprung_test(${name} SOURCES ${src} LABELS "${labels}")
endforeach()
# the feedback walker's 52 ten-second runs: about 3 min of one core when idle
set_tests_properties(test_sm_feedback PROPERTIES TIMEOUT 600)

# test_cli_options: the CLI's option tables (cli/options.c) with the shared pieces they call
target_sources(test_cli_options PRIVATE ${PROJECT_SOURCE_DIR}/cli/options.c ${PROJECT_SOURCE_DIR}/cli/common.c)
target_include_directories(test_cli_options PRIVATE ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(test_cli_options PRIVATE sprung_json)

# libsprung exports no robot or study symbol; libsprung_models exports its whole API
add_test(NAME nm_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/nm_layers_test.sh $<TARGET_FILE:sprung>
                                $<TARGET_FILE:sprung_models> ${PROJECT_SOURCE_DIR}/include/sprung/analysis ${PROJECT_SOURCE_DIR}/include/sprung/robots)
set_tests_properties(nm_layers PROPERTIES LABELS "unit" TIMEOUT 60)

# every public declaration is documented: doxygen over include/sprung prints no warning (skipped
# without doxygen)
add_test(NAME doxygen_warnings COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/doxygen_warnings_test.sh ${PROJECT_SOURCE_DIR}
                                       ${PROJECT_BINARY_DIR}/doxygen-warnings)
set_tests_properties(doxygen_warnings PROPERTIES LABELS "unit" TIMEOUT 120 SKIP_RETURN_CODE 77)

# every relative link in the Markdown files (README, docs/, the folders' READMEs) resolves
add_test(NAME docs_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS "unit" TIMEOUT 60 SKIP_RETURN_CODE 77)

# test_alloc replaces malloc in its executable; the sanitizers own malloc, so there it skips
if(SPRUNG_SANITIZE)
  target_compile_definitions(test_alloc PRIVATE SPRUNG_ALLOC_SKIP)
endif()

# the command-line tool: exit codes and messages for good and bad input
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS "unit;cli" TIMEOUT 120)

# test_actuators loads the example user plugin (examples/user_plugin/my_bsea.c) by path
target_compile_definitions(test_actuators PRIVATE SPRUNG_USER_PLUGIN="$<TARGET_FILE:my_bsea>")
add_dependencies(test_actuators my_bsea)

# a plugin built against the frozen plugin ABI 1 header (tests/abi_v1/plugin.h, not the current
# one), loaded by test_plugin_abi through today's loader; hidden visibility, like a careful user
add_library(v1_spring MODULE ${CMAKE_CURRENT_SOURCE_DIR}/abi_v1/v1_spring.c)
target_include_directories(v1_spring PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/abi_v1 ${PROJECT_SOURCE_DIR}/include
                                             ${PROJECT_BINARY_DIR}/include)
target_compile_options(v1_spring PRIVATE ${SPRUNG_C_FLAGS})
set_target_properties(v1_spring PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
target_compile_definitions(test_plugin_abi PRIVATE SPRUNG_V1_PLUGIN="$<TARGET_FILE:v1_spring>"
                                                   SPRUNG_USER_PLUGIN="$<TARGET_FILE:my_bsea>")
add_dependencies(test_plugin_abi v1_spring my_bsea)

# the option tables behind every command: both value forms, suggestions, known names, help = parser
add_test(NAME cli_options COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_options_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_options PROPERTIES LABELS "unit;cli" TIMEOUT 120)

# `sprung plugins` and --actuator
add_test(NAME cli_plugins COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_plugins_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_plugins PROPERTIES LABELS "unit;cli" TIMEOUT 120)

# `sprung drop` and `sprung study`
add_test(NAME cli_drop COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_drop_test.sh $<TARGET_FILE:sprung_cli>)
set_tests_properties(cli_drop PROPERTIES LABELS "slow;cli" TIMEOUT 120)
# seed 003's accuracy: two drops with `sprung drop`'s default integration against the stored
# reference (RK4 at 1e-6 s, the golden file tests/golden/seed003_reference.json) within 0.5 %.
# The full table is `scripts/seed003_accuracy.py compare`; the regen-golden target (below)
# remakes the reference after a change to the robots or metrics.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME seed003_accuracy COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/seed003_accuracy.py drops
           ${CMAKE_CURRENT_SOURCE_DIR}/golden/seed003_reference.json $<TARGET_FILE:sprung_cli> "stiff 0.15 m" "b-SEA 1 x 87")
  set_tests_properties(seed003_accuracy PROPERTIES LABELS "unit;validation" TIMEOUT 120)
endif()

# The golden files, tests/golden/ (sprung's own output, stored; the tests' inputs are in
# tests/data/), and the one way to rewrite them all after an intended change:
#   cmake --build build --target regen-golden      (scripts/regen-golden also shows the diff)
#   drop_metrics.csv        test_regression_drop --regen FILE: every drop metric and its tolerance
#                           (the spread over twenty perturbed runs; medians of five for the
#                           round-off-sensitive cases), about a minute
#   seed003_reference.json  `sprung study seed003` with RK4 at 1e-6 s over the whole study, read by
#                           scripts/seed003_accuracy.py reference (tens of CPU minutes, on all cores)
# Review the diff before committing.
cmake_host_system_information(RESULT _sprung_ncpu QUERY NUMBER_OF_LOGICAL_CORES)
set(_regen_commands
  COMMAND test_regression_drop --regen ${CMAKE_CURRENT_SOURCE_DIR}/golden/drop_metrics.csv)
set(_regen_depends test_regression_drop)
if(Python3_FOUND)
  list(APPEND _regen_commands
    COMMAND $<TARGET_FILE:sprung_cli> study seed003 --integrator rk4 --dt 1e-6 --fresh --jobs ${_sprung_ncpu}
            --out ${PROJECT_BINARY_DIR}/seed003-reference
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/seed003_accuracy.py reference
            ${PROJECT_BINARY_DIR}/seed003-reference ${CMAKE_CURRENT_SOURCE_DIR}/golden/seed003_reference.json
            --made-by "sprung study seed003 --integrator rk4 --dt 1e-6 (cmake --build build --target regen-golden)")
  list(APPEND _regen_depends sprung_cli)
else()
  message(STATUS "Python 3 not found: regen-golden cannot remake tests/golden/seed003_reference.json")
endif()
add_custom_target(regen-golden ${_regen_commands}
  DEPENDS ${_regen_depends}
  COMMENT "Regenerating the golden files in tests/golden/ (drop metrics; seed 003's RK4 reference: tens of CPU minutes)"
  VERBATIM USES_TERMINAL)

# `sprung study seed000` and `seed002`: readings, sensitivity, three-status findings
add_test(NAME cli_study_walkers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_study_walkers_test.sh $<TARGET_FILE:sprung_cli>)
set_tests_properties(cli_study_walkers PROPERTIES LABELS "slow;cli" TIMEOUT 180)
# the study numbers the docs quote are generated (scripts/docs_numbers.py): a fresh run must match
add_test(NAME study_docs_numbers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_numbers_test.sh $<TARGET_FILE:sprung_cli>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(study_docs_numbers PROPERTIES LABELS "slow;cli" TIMEOUT 400)
# --backend on drop --variant, walk and the studies (quick); seed003 and seed001 on both backends:
# every finding's status the same, seed003's tabulated metrics within 0.1 % (seed001's 10 s walks
# are ill-conditioned: a 1e-9 change of the step moves them as much as the backend does)
add_test(NAME backends_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_backends_studies.sh $<TARGET_FILE:sprung_cli>
         ${PROJECT_SOURCE_DIR} quick)
set_tests_properties(backends_cli PROPERTIES LABELS "unit;cli" TIMEOUT 120)
add_test(NAME backends_seed003 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_backends_studies.sh $<TARGET_FILE:sprung_cli>
         ${PROJECT_SOURCE_DIR} seed003)
set_tests_properties(backends_seed003 PROPERTIES LABELS "slow;cli;validation" TIMEOUT 300)
# seed001 on both backends takes 3 to 7 minutes of two cores: outside the default run
# (-DSPRUNG_LONG_TESTS=ON adds it)
if(SPRUNG_LONG_TESTS)
  add_test(NAME backends_seed001 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_backends_studies.sh $<TARGET_FILE:sprung_cli>
           ${PROJECT_SOURCE_DIR} seed001)
  set_tests_properties(backends_seed001 PROPERTIES LABELS "slow;cli;validation" TIMEOUT 2400)
endif()
# `sprung walk` and `sprung study seed001`
add_test(NAME cli_walk COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_walk_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_walk PROPERTIES LABELS "unit;cli" TIMEOUT 120)
# --terrain for sim, drop and walk; <collision> shapes; bad terrain input
add_test(NAME cli_terrain COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_terrain_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_terrain PROPERTIES LABELS "unit;cli" TIMEOUT 120)
# `sprung view`, --poses, --animate and PDF figures
add_test(NAME cli_view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_view_test.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_view PROPERTIES LABELS "unit;cli" TIMEOUT 120)
# the MJCF port of the MuJoCo benchmarks reproduces sprung's dynamics (only with MuJoCo)
if(SPRUNG_HAVE_MUJOCO)
  sprung_test(mjcf_export_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mjcf_export_test.c
              ${PROJECT_SOURCE_DIR}/bench/mjcf_export.c LABELS "unit;bench")
  target_include_directories(mjcf_export_test PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  target_link_libraries(mjcf_export_test PRIVATE sprung_mujoco)
endif()
# the installed package: cmake --install to a scratch prefix, examples built outside the tree
# with find_package(sprung) and with pkg-config (tests/package_test.sh)
add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package PROPERTIES LABELS "slow;package" TIMEOUT 300)
# your own robot, end to end: two public robots as published dropped with no edit, bad input
find_package(Python3 COMPONENTS Interpreter QUIET)
add_test(NAME cli_own_robot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_own_robot_test.sh $<TARGET_FILE:sprung_cli>
                                    ${PROJECT_SOURCE_DIR} ${Python3_EXECUTABLE})
set_tests_properties(cli_own_robot PROPERTIES LABELS "slow;cli;validation" TIMEOUT 600)
# `sprung sweep`: threads, MPI, resuming, failures, bad specs
add_test(NAME cli_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep_test.sh $<TARGET_FILE:sprung_cli> ${SPRUNG_HAVE_MPI})
set_tests_properties(cli_sweep PROPERTIES LABELS "slow;cli" TIMEOUT 300)
# the Python package (pytest): against the C library bit for bit, NumPy views, errors, threads
if(SPRUNG_HAVE_PYTHON)
  add_executable(py_ref_run py_ref_run.c)
  target_compile_options(py_ref_run PRIVATE ${SPRUNG_C_FLAGS})
  target_link_libraries(py_ref_run PRIVATE sprung_models sprung)
  execute_process(COMMAND ${SPRUNG_PYTHON} -c "import pytest" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest EQUAL 0)
    add_test(NAME python COMMAND ${SPRUNG_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
    set_tests_properties(python PROPERTIES LABELS "unit;python" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SPRUNG_SOURCE_DIR=${PROJECT_SOURCE_DIR};SPRUNG_CLI=$<TARGET_FILE:sprung_cli>;SPRUNG_PY_REF=$<TARGET_FILE:py_ref_run>;SPRUNG_USER_PLUGIN=$<TARGET_FILE:my_bsea>")
  else()
    message(STATUS "pytest not found (Debian python3-pytest): the Python tests are skipped")
  endif()
  # the wheel as a user builds and installs it (pip wheel against an installed sprung, a venv)
  add_test(NAME python_wheel COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_wheel_test.sh ${SPRUNG_PYTHON}
                                     ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_wheel PROPERTIES LABELS "slow;python;package" TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# hostile and careless input (tests/hostile/): the library's cases, the command line's (exit codes,
# messages, inputs byte-for-byte unchanged) and the fuzzers' regression inputs, replayed
sprung_test(test_hostile SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_hostile.c LABELS "unit;hostile")
sprung_test(test_corpus SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_corpus.c ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_urdf.c
            LABELS "unit;hostile")
target_compile_definitions(test_corpus PRIVATE SPRUNG_FUZZ_REPLAY)
# hostile mesh files (issue 29) and the mesh fuzzer's regression inputs (tests/hostile/corpus_mesh/)
sprung_test(test_hostile_mesh SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_hostile_mesh.c
            ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_mesh.c LABELS "unit;hostile")
target_compile_definitions(test_hostile_mesh PRIVATE SPRUNG_FUZZ_REPLAY)
# the sweep spec fuzzer's regression inputs and seeds, through its target (cli/sweep.c, nothing run)
sprung_test(test_corpus_sweep SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_corpus_sweep.c
            ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_sweep_spec.c ${PROJECT_SOURCE_DIR}/cli/sweep.c LABELS "unit;hostile")
target_compile_definitions(test_corpus_sweep PRIVATE SPRUNG_FUZZ_REPLAY)
target_include_directories(test_corpus_sweep PRIVATE ${PROJECT_SOURCE_DIR}/cli ${PROJECT_SOURCE_DIR}/json)
target_link_libraries(test_corpus_sweep PRIVATE sprung_json PkgConfig::SQLITE3 PkgConfig::CJSON Threads::Threads)
# `sprung sweep` against hostile specs: timeouts, code without consent, keys, changed files, outputs
add_test(NAME cli_hostile_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cli_hostile_sweep.sh $<TARGET_FILE:sprung_cli>
                                        ${PROJECT_SOURCE_DIR} ${SPRUNG_HAVE_MPI})
set_tests_properties(cli_hostile_sweep PROPERTIES LABELS "unit;cli;hostile" TIMEOUT 120)
sprung_test(test_hostile_terrain SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_hostile_terrain.c
            ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_terrain.c LABELS "unit;hostile")
target_compile_definitions(test_hostile_terrain PRIVATE SPRUNG_FUZZ_REPLAY)
add_test(NAME cli_hostile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cli_hostile.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_hostile PROPERTIES LABELS "unit;cli;hostile" TIMEOUT 180)
# terrain files against the command line (issue 29)
add_test(NAME cli_hostile_terrain COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cli_hostile_terrain.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_hostile_terrain PROPERTIES LABELS "unit;cli;hostile" TIMEOUT 120)
# issue 29: the integrator tolerances (library and CLI) and drops that measured nothing
sprung_test(test_hostile_py SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_hostile_py.c LABELS "unit;hostile")
add_test(NAME cli_hostile_py COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cli_hostile_py.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_hostile_py PROPERTIES LABELS "unit;cli;hostile" TIMEOUT 120)
# the view's limits, outputs against every input the model reads, signals (issue 29)
add_test(NAME cli_hostile_view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cli_hostile_view.sh $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_hostile_view PROPERTIES LABELS "unit;cli;hostile" TIMEOUT 120)
# the animated view in a real browser (Debian chromium, headless): loads without errors, the
# slider moves the robot; screenshots kept in the build tree's browser/ folder. Skipped (77)
# without chromium.
find_program(SPRUNG_CHROMIUM NAMES chromium chromium-browser)
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME browser COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py
           $<TARGET_FILE:sprung_cli> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/browser "${SPRUNG_CHROMIUM}")
  set_tests_properties(browser PROPERTIES LABELS "slow;browser" SKIP_RETURN_CODE 77 TIMEOUT 240)
endif()

# test_json tests the private JSON writer (json/json_out.h) of libsprung_models and the CLI
target_link_libraries(test_json PRIVATE sprung_json)

# The dynamics suites once more on the native backend (tests/fixtures.h: fx_compile reads
# SPRUNG_TEST_BACKEND); same labels as the originals. The golden-file suites are not repeated:
# their pins are Bullet's bits (tests/test_backends.c checks the backends against each other).
foreach(name test_engine test_crba test_integrators test_events test_contact test_actuators test_tendons
             test_losses test_geom test_alloc test_biobiped test_hostile)
  get_test_property(${name} LABELS labels)
  add_test(NAME ${name}_native COMMAND ${name})
  set_tests_properties(${name}_native PROPERTIES LABELS "${labels}" TIMEOUT 120 ENVIRONMENT SPRUNG_TEST_BACKEND=native)
endforeach()

# PDF figures reach fontconfig through cairo: its lifetime caches are not leaks of sprung's
# (test_plot and cli_view draw PDFs; both are in the unit label the ASan build runs)
if(SPRUNG_SANITIZE)
  set_tests_properties(test_plot cli_view test_hostile_mesh PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()

# every test above: exactly one of unit and slow; timeouts scaled under the sanitizers
sprung_test_policy()
