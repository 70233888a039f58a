find_package(GTest REQUIRED)
include(GoogleTest)

# <library>/<module>_test.cpp, one executable per module, grouped by the library it tests.
set(WALLFOLLOW_UNIT_TESTS
  core/env
  core/lidar
  core/map_loader
  core/perception
  core/reward
  core/text
  core/wall_index
  learning/e2e
  learning/learner
  learning/qtable
  learning/stats
  learning/suite
  learning/trainer
  learning/world_tally
  io/config
  io/policy
  io/robot_profile
  io/run_store
  io/sweep
  figures/figures
)
# Mesa keeps a few one-time allocations of libOSMesa (never unloaded) alive at exit: lsan.supp.
# The allocation test replaces malloc, which the sanitizers also do. Under the sanitizers, llvmpipe
# renders on the calling thread: LeakSanitizer's tracer can crash stopping its worker threads. The
# tracer (GCC 12) can also crash, signal 11 near address 0, reading the thread-local storage of a
# process that has dlopen'ed OSMesa, depending on the memory layout (seen on cli.ros_map);
# use_tls=0 leaves thread-local storage out of the scan (use_ld_allocations=0 did not help).
if(NOT WALLFOLLOW_SANITIZE)
  list(APPEND WALLFOLLOW_UNIT_TESTS core/alloc)
  set(WALLFOLLOW_TEST_ENV
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
else()
  set(WALLFOLLOW_TEST_ENV
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0:use_tls=0"
      "LP_NUM_THREADS=0")
endif()
foreach(path IN LISTS WALLFOLLOW_UNIT_TESTS)
  get_filename_component(name ${path} NAME)
  add_executable(${name}_test ${path}_test.cpp)
  target_include_directories(${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name}_test PRIVATE wallfollow_io wallfollow_figures wallfollow_warnings
                                             GTest::gtest_main)
  target_compile_definitions(${name}_test PRIVATE WALLFOLLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name}_test PROPERTIES WALLFOLLOW_DRIVER ON)
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")
endforeach()

# Command-line smoke tests: each case of cli_test.sh is one ctest test.
set(WALLFOLLOW_CLI_CASES help version train_and_eval bad_flag bad_seed unknown_set_key
    malformed_map start_in_wall bad_qtable no_partial_output ros_map eval_custom_task
    sweep_threads sweep_grid_eval shard_merge batch_threads sweep_interrupt figures
    figures_without_osmesa default_recipe gen_suite map_preview flag_typos map_suggest run_script per_world
    map_bounded resume_after_kill output_folders robot_profile policy_file hostile_paths
    hostile_specs hostile_outputs interrupts unreadable_inputs hostile_round3 hostile_round4
    hostile_round7 hostile_round8 hostile_round9)
foreach(case IN LISTS WALLFOLLOW_CLI_CASES)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE_DIR:wallfollow-train>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${case} PROPERTIES ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")
endforeach()

# The quoted outputs of README.md and docs/*.md are what the programs print now (times and rates
# masked); scripts/docs rewrites them.
add_test(NAME docs.quoted_outputs
         COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/docs --check $<TARGET_FILE_DIR:wallfollow-train>)
set_tests_properties(docs.quoted_outputs PROPERTIES ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")

# The benchmark must keep running: a tiny smoke run, no thresholds.
add_test(NAME bench.smoke
         COMMAND wallfollow-bench --repeats 1 --steps 2000 --poses 50 --threads 2)
set_tests_properties(bench.smoke PROPERTIES PASS_REGULAR_EXPRESSION "lidar_speedup")

# The feasibility search finds (and replays) a table for the U-turn at the 1.5x speed set.
add_test(NAME tools.action_search
         COMMAND action-search --maps ${PROJECT_SOURCE_DIR}/maps/u_turn.yaml --beam 20 --table
                 --set actions.linear=0.3,0.75,1.2)
set_tests_properties(tools.action_search PROPERTIES
                     PASS_REGULAR_EXPRESSION "u_turn, yes \\(replayed\\).*u_turn PASS")

# cmake --install, find_package(wallfollow) from a downstream project, installed programs' maps.
# (Not under the sanitizers: the installed libraries would need them in every downstream link.)
if(NOT WALLFOLLOW_SANITIZE)
  add_test(NAME install.downstream
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.downstream PROPERTIES PASS_REGULAR_EXPRESSION "PASS: install")
endif()

# A throw-away single-node Slurm: the README's array submission, a cancelled and resubmitted task,
# the merge equal to one sweep (scripts/slurm-test; skipped when Slurm is not installed).
add_test(NAME slurm.array COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm-test ${PROJECT_BINARY_DIR})
set_tests_properties(slurm.array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 400
                                            RUN_SERIAL TRUE ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")

# The pure-Python encoder against the C++ perception on reference logs, and the ROS nodes' logic
# with fake messages (python/tests; skipped without python3-numpy and python3-pytest).
add_test(NAME python.encoder
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_test.sh $<TARGET_FILE_DIR:wallfollow-train>
                 ${PROJECT_SOURCE_DIR})
# Under the sanitizers the bindings are instrumented but the interpreter is not: pytest runs with
# the compiler's ASan and UBSan runtimes preloaded (LeakSanitizer off: Python keeps its objects
# alive at exit), and a UBSan finding fails the test.
set(WALLFOLLOW_PYTHON_TEST_ENV ${WALLFOLLOW_TEST_ENV})
if(WALLFOLLOW_SANITIZE)
  foreach(runtime asan ubsan)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                    OUTPUT_VARIABLE lib_${runtime} OUTPUT_STRIP_TRAILING_WHITESPACE)
  endforeach()
  list(APPEND WALLFOLLOW_PYTHON_TEST_ENV "WALLFOLLOW_PYTEST_PRELOAD=${lib_asan}:${lib_ubsan}")
endif()
set_tests_properties(python.encoder PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300
                                               ENVIRONMENT "${WALLFOLLOW_PYTHON_TEST_ENV}")

# ROS 1 for real (tests/ros1_test.sh): a rosmaster on loopback, the simulator node and the table
# node roslaunched on the six shipped courses (skipped only without ROS 1 or the bindings).
add_test(NAME ros1.sim
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros1_test.sh $<TARGET_FILE_DIR:wallfollow-train>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(ros1.sim PROPERTIES LABELS ros SKIP_RETURN_CODE 77 TIMEOUT 300
                                         ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")
# The same for a TurtleBot3 Burger policy in its world: its own label (ros_turtlebot3), as it adds
# 10-20 s (ctest -LE ros_turtlebot3 leaves it out).
add_test(NAME ros1.turtlebot3
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros1_test.sh $<TARGET_FILE_DIR:wallfollow-train>
                 ${PROJECT_SOURCE_DIR} turtlebot3)
set_tests_properties(ros1.turtlebot3 PROPERTIES LABELS "ros;ros_turtlebot3" SKIP_RETURN_CODE 77
                                                TIMEOUT 300 ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")

# The ROS 2 package built by colcon (from PyPI, in a throw-away venv) and its node on a fake rclpy.
add_test(NAME ros2.colcon
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ros2_test.sh $<TARGET_FILE_DIR:wallfollow-train>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(ros2.colcon PROPERTIES LABELS ros SKIP_RETURN_CODE 77 TIMEOUT 300
                                            ENVIRONMENT "${WALLFOLLOW_TEST_ENV}")

# pip install . at the root in a throw-away venv (pyenv's Python when there is one), and the Python
# tests against the installed package; skipped (77) when pip cannot reach its index. Not under the
# sanitizers: the extension would need them in the interpreter.
if(NOT WALLFOLLOW_SANITIZE)
  add_test(NAME python.pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pip_install PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 LABELS pip)
endif()

# The long tests first: on a fresh clone ctest has no timings of its own and would start them in
# the order above, leaving the 2-minute pip build to run alone at the end. COST is their Release time
# in seconds from a CI run (ctest starts the costliest first).
foreach(slow IN ITEMS python.pip_install:120 python.encoder:52 ros1.sim:41 ros2.colcon:20
                      docs.quoted_outputs:12 bench.smoke:12 ros1.turtlebot3:10
                      cli.resume_after_kill:9 cli.default_recipe:5 cli.figures:5 cli.interrupts:4)
  string(REPLACE ":" ";" slow "${slow}")
  list(GET slow 0 name)
  list(GET slow 1 cost)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${cost})
  endif()
endforeach()

add_subdirectory(fuzz)
