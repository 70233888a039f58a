# Fuzz targets, one per parser. In the ordinary build each is a replay program run by ctest over
# its seed corpus and every crash kept in regressions/ (fuzz.replay.*); with -DWALLFOLLOW_FUZZ=ON
# and clang they are libFuzzer programs (scripts/fuzz).
set(WALLFOLLOW_FUZZ_TARGETS map ros_map config qtable run_record specs policy)
foreach(name IN LISTS WALLFOLLOW_FUZZ_TARGETS)
  if(WALLFOLLOW_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
    add_test(NAME fuzz.replay.${name}
             COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
  endif()
  target_link_libraries(fuzz_${name} PRIVATE wallfollow_io wallfollow_warnings)
  set_target_properties(fuzz_${name} PROPERTIES WALLFOLLOW_DRIVER ON)
endforeach()
