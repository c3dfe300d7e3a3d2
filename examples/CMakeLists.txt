# examples: each is also a test (label: example)

# a user actuator plugin, built as a loadable module against the public plugin header only
add_library(my_bsea MODULE user_plugin/my_bsea.c)
target_include_directories(my_bsea PRIVATE $<TARGET_PROPERTY:sprung,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_options(my_bsea PRIVATE ${SPRUNG_C_FLAGS})
# hidden by default: only what SPR_PLUGIN_EXPORT marks (spr_plugin_entry) is exported
set_target_properties(my_bsea PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)

add_executable(swap_actuator swap_actuator.c)
target_compile_options(swap_actuator PRIVATE ${SPRUNG_C_FLAGS})
target_compile_definitions(swap_actuator PRIVATE SPRUNG_MODELS_DIR="${PROJECT_SOURCE_DIR}/examples/urdf")
target_link_libraries(swap_actuator PRIVATE sprung_models sprung)
target_compile_definitions(swap_actuator PRIVATE _DEFAULT_SOURCE)
add_dependencies(swap_actuator my_bsea)
add_test(NAME example_swap_actuator COMMAND swap_actuator $<TARGET_FILE:my_bsea>)
set_tests_properties(example_swap_actuator PROPERTIES LABELS "example" TIMEOUT 120)

# the tutorial: a model built in C, stepped, its energy ledger read
add_executable(hello_pendulum hello_pendulum.c)
target_compile_options(hello_pendulum PRIVATE ${SPRUNG_C_FLAGS})
target_link_libraries(hello_pendulum PRIVATE sprung_models sprung)
target_compile_definitions(hello_pendulum PRIVATE _DEFAULT_SOURCE)
add_test(NAME example_hello_pendulum COMMAND hello_pendulum)
set_tests_properties(example_hello_pendulum PROPERTIES LABELS "example" TIMEOUT 60)

# seed 003's question as a user would ask it: sweep heights, find the critical one
add_executable(drop_sweep drop_sweep.c)
target_compile_options(drop_sweep PRIVATE ${SPRUNG_C_FLAGS})
target_link_libraries(drop_sweep PRIVATE sprung_models sprung)
target_compile_definitions(drop_sweep PRIVATE _DEFAULT_SOURCE)
add_test(NAME example_drop_sweep COMMAND drop_sweep)
set_tests_properties(example_drop_sweep PROPERTIES LABELS "example" TIMEOUT 120)
