# The test suite's policy, applied by sprung_test_policy() to every test of the folder whose
# CMakeLists.txt calls it, at its end (tests/, examples/; CMake 3.22 reaches another folder's
# tests only from that folder):
#  - labels: each test has exactly one of `unit` (the fast gate: `ctest -L unit`, under two
#    minutes on two cores) and `slow` (studies, sweeps, the package, the browser, long
#    validation), plus its kinds (validation, regression, cli, python, hostile, threads,
#    example, browser, package, bench); a test without one or with both stops the configure.
#  - timeouts: the sanitizers run several times slower, so under SPRUNG_SANITIZE or SPRUNG_TSAN
#    every test's TIMEOUT is multiplied by SPRUNG_TEST_TIMEOUT_FACTOR (4 there, else 1).
if(SPRUNG_SANITIZE OR SPRUNG_TSAN OR SPRUNG_FUZZ)
  set(_sprung_timeout_default 4)
else()
  set(_sprung_timeout_default 1)
endif()
set(SPRUNG_TEST_TIMEOUT_FACTOR ${_sprung_timeout_default} CACHE STRING
    "Factor applied to every test's TIMEOUT (default 4 under the sanitizers, else 1)")
if(NOT (SPRUNG_SANITIZE OR SPRUNG_TSAN OR SPRUNG_FUZZ) AND NOT SPRUNG_TEST_TIMEOUT_FACTOR EQUAL 1)
  message(STATUS "tests: timeouts multiplied by ${SPRUNG_TEST_TIMEOUT_FACTOR} (SPRUNG_TEST_TIMEOUT_FACTOR)")
endif()

function(sprung_test_policy)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t ${tests})
    get_test_property(${t} LABELS labels)
    set(speed 0)
    foreach(l unit slow)
      if(l IN_LIST labels)
        math(EXPR speed "${speed} + 1")
      endif()
    endforeach()
    if(NOT speed EQUAL 1)
      message(FATAL_ERROR "test ${t} (${CMAKE_CURRENT_SOURCE_DIR}) has the labels '${labels}': give it exactly "
                          "one of unit and slow (cmake/test_policy.cmake)")
    endif()
    get_test_property(${t} TIMEOUT timeout)
    if(NOT timeout)
      message(FATAL_ERROR "test ${t} (${CMAKE_CURRENT_SOURCE_DIR}) has no TIMEOUT")
    endif()
    if(NOT SPRUNG_TEST_TIMEOUT_FACTOR EQUAL 1)
      math(EXPR timeout "${timeout} * ${SPRUNG_TEST_TIMEOUT_FACTOR}")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${timeout})
    endif()
  endforeach()
endfunction()
