# sprung benchmarks: timings are printed, never asserted (these machines are noisy).
add_executable(bench_chain bench_chain.c)
target_compile_options(bench_chain PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
target_link_libraries(bench_chain PRIVATE sprung_models sprung) # biped7.urdf uses preset="biobiped"
target_compile_definitions(bench_chain PRIVATE _DEFAULT_SOURCE)

# the armature correction's two paths (engine/step.c) against nv: where SPR__DENSE_MAX_NV comes from
add_executable(bench_dense bench_dense.c)
target_compile_options(bench_dense PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
target_link_libraries(bench_dense PRIVATE sprung_static) # forces the path through the model's private flag
target_compile_definitions(bench_dense PRIVATE _DEFAULT_SOURCE)

# CPU time per step of URDF robots, for one build against another (built by hand against an
# older tree too: its header says how)
add_executable(bench_backend_steps bench_backend_steps.c)
target_compile_options(bench_backend_steps PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
target_link_libraries(bench_backend_steps PRIVATE sprung)
target_compile_definitions(bench_backend_steps PRIVATE _DEFAULT_SOURCE)

# sprung against MuJoCo on the same models (MJCF written from the compiled sprung model)
if(SPRUNG_HAVE_MUJOCO)
  add_library(sprung_mjcf STATIC mjcf_export.c)
  target_compile_options(sprung_mjcf PRIVATE ${SPRUNG_C_FLAGS})
  target_include_directories(sprung_mjcf PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sprung_mjcf PUBLIC sprung)
  target_link_libraries(sprung_mjcf PUBLIC sprung_mujoco)
  target_compile_definitions(sprung_mjcf PRIVATE _DEFAULT_SOURCE)

  add_executable(bench_mujoco bench_mujoco.c)
  target_compile_options(bench_mujoco PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
  target_compile_definitions(bench_mujoco PRIVATE SPRUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(bench_mujoco PRIVATE sprung_mjcf sprung_models sprung m)
  target_compile_definitions(bench_mujoco PRIVATE _DEFAULT_SOURCE)

  # work-precision of the integrators, sprung's and MuJoCo's (bench_workprec.c)
  add_executable(bench_workprec bench_workprec.c)
  target_compile_options(bench_workprec PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
  target_link_libraries(bench_workprec PRIVATE sprung_mjcf sprung_models sprung m)
  target_compile_definitions(bench_workprec PRIVATE _DEFAULT_SOURCE)

  # contact cost per step on mesh and height-field terrain against the plane special case
  add_executable(bench_terrain bench_terrain.c)
  target_compile_options(bench_terrain PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
  target_link_libraries(bench_terrain PRIVATE sprung_mjcf sprung m)
  target_compile_definitions(bench_terrain PRIVATE _DEFAULT_SOURCE)

  # the public URDF corpus: load counts and dynamics against MuJoCo's own URDF import
  add_executable(urdf_public urdf_public.c)
  target_compile_options(urdf_public PRIVATE ${SPRUNG_C_FLAGS} -Wno-missing-prototypes)
  target_compile_definitions(urdf_public PRIVATE _DEFAULT_SOURCE SPRUNG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(urdf_public PRIVATE sprung sprung_mujoco m)
  if(BUILD_TESTING)
    add_test(NAME urdf_public_mujoco COMMAND urdf_public --check)
    set_tests_properties(urdf_public_mujoco PROPERTIES LABELS "slow;bench" TIMEOUT 300)
  endif()
endif()

# `cmake --build build --target bench`: every benchmark, one table (bench/run)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_custom_target(bench
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run --build ${PROJECT_BINARY_DIR}
    DEPENDS bench_chain sprung_cli $<$<BOOL:${SPRUNG_HAVE_MUJOCO}>:bench_mujoco> $<$<BOOL:${SPRUNG_HAVE_MUJOCO}>:bench_terrain> $<$<BOOL:${SPRUNG_HAVE_MUJOCO}>:bench_workprec>
    USES_TERMINAL VERBATIM)
endif()

# every test exactly one of unit and slow, timeouts scaled under the sanitizers (cmake/test_policy.cmake)
if(COMMAND sprung_test_policy)
  sprung_test_policy()
endif()
