find_package(GTest REQUIRED)
include(GoogleTest)

set(WALLFOLLOW_UNIT_TESTS
  alloc
  config
  e2e
  env
  figures
  learner
  lidar
  map_loader
  perception
  qtable
  reward
  sweep
  trainer
)
foreach(name IN LISTS WALLFOLLOW_UNIT_TESTS)
  add_executable(${name}_test ${name}_test.cpp)
  target_link_libraries(${name}_test PRIVATE wallfollow wallfollow_warnings GTest::gtest_main)
  target_compile_definitions(${name}_test PRIVATE WALLFOLLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60)
endforeach()

# Command-line smoke tests: each case of cli_test.sh is one ctest test.
set(WALLFOLLOW_CLI_CASES help version train_and_eval bad_flag bad_seed unknown_set_key
    malformed_map start_in_wall bad_qtable no_partial_output ros_map eval_custom_task
    sweep_threads sweep_grid_eval shard_merge batch_threads sweep_interrupt figures
    figures_without_osmesa)
foreach(case IN LISTS WALLFOLLOW_CLI_CASES)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case} $<TARGET_FILE_DIR:wallfollow-train>
                   ${PROJECT_SOURCE_DIR})
endforeach()

# The benchmark must keep running: a tiny smoke run, no thresholds.
add_test(NAME bench.smoke
         COMMAND wallfollow-bench --repeats 1 --steps 2000 --poses 50 --threads 2)
set_tests_properties(bench.smoke PROPERTIES PASS_REGULAR_EXPRESSION "lidar_speedup")
