# examples: each is also a test (labels: unit;example). This file builds them inside sprung's tree
# (add_subdirectory) and, unchanged, as a project of its own against an installed sprung:
#   cmake -S examples -B build-ex -DCMAKE_PREFIX_PATH=/where/sprung/is/installed
# (tests/package_test.sh does exactly that from a scratch prefix).
cmake_minimum_required(VERSION 3.22)
if(NOT TARGET sprung::sprung)
  project(sprung_examples LANGUAGES C)
  find_package(sprung 0.4 REQUIRED)
  enable_testing()
  set(EX_FLAGS -Wall -Wextra)
  # the installed sample models
  set(EX_URDF_DIR "${sprung_URDF_DIR}")
else()
  set(EX_FLAGS ${SPRUNG_C_FLAGS})
  set(EX_URDF_DIR "${PROJECT_SOURCE_DIR}/examples/urdf")
endif()

# a user actuator plugin, built as a loadable module against the public plugin header only
# (the include path of sprung::sprung, without linking the library)
add_library(my_bsea MODULE user_plugin/my_bsea.c)
target_include_directories(my_bsea PRIVATE $<TARGET_PROPERTY:sprung::sprung,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(my_bsea PRIVATE ${EX_FLAGS})
# hidden by default: only what SPR_PLUGIN_EXPORT marks (spr_plugin_entry) is exported
set_target_properties(my_bsea PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)

# swap the built-in b-SEA for the user plugin on one robot: same trajectory
add_executable(swap_actuator swap_actuator.c)
target_compile_options(swap_actuator PRIVATE ${EX_FLAGS})
target_compile_definitions(swap_actuator PRIVATE SPRUNG_MODELS_DIR="${EX_URDF_DIR}")
target_link_libraries(swap_actuator PRIVATE sprung::sprung)
add_dependencies(swap_actuator my_bsea)
add_test(NAME example_swap_actuator COMMAND swap_actuator $<TARGET_FILE:my_bsea>)
set_tests_properties(example_swap_actuator PROPERTIES LABELS "unit;example" TIMEOUT 120)

# the tutorial: a model built in C, stepped, its energy ledger read (engine only)
add_executable(hello_pendulum hello_pendulum.c)
target_compile_options(hello_pendulum PRIVATE ${EX_FLAGS})
target_link_libraries(hello_pendulum PRIVATE sprung::sprung)
add_test(NAME example_hello_pendulum COMMAND hello_pendulum)
set_tests_properties(example_hello_pendulum PROPERTIES LABELS "unit;example" TIMEOUT 60)

# seed 003's question as a user would ask it: sweep heights, find the critical one (models layer)
add_executable(drop_sweep drop_sweep.c)
target_compile_options(drop_sweep PRIVATE ${EX_FLAGS})
target_link_libraries(drop_sweep PRIVATE sprung::models)
add_test(NAME example_drop_sweep COMMAND drop_sweep)
set_tests_properties(example_drop_sweep PROPERTIES LABELS "unit;example" TIMEOUT 120)

# the Python examples (in sprung's tree, with the package built into build/python)
if(SPRUNG_HAVE_PYTHON)
  set(_pyenv "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg")
  add_test(NAME example_python_drop_sweep COMMAND ${SPRUNG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/drop_sweep.py
           ${CMAKE_CURRENT_BINARY_DIR}/drop_sweep.png)
  add_test(NAME example_python_swap_actuators COMMAND ${SPRUNG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/swap_actuators.py
           ${EX_URDF_DIR}/bsea_pendulum.urdf)
  add_test(NAME example_python_pd_controller COMMAND ${SPRUNG_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python/pd_controller.py
           ${EX_URDF_DIR}/bsea_pendulum.urdf)
  foreach(t drop_sweep swap_actuators pd_controller)
    set_tests_properties(example_python_${t} PROPERTIES LABELS "unit;example;python" TIMEOUT 180 ENVIRONMENT "${_pyenv}")
  endforeach()
endif()

# in sprung's tree: every test exactly one of unit and slow, timeouts scaled under the sanitizers
# (cmake/test_policy.cmake; not in a project of its own)
if(COMMAND sprung_test_policy)
  sprung_test_policy()
endif()
