cmake_minimum_required(VERSION 3.25)
project(wallfollow VERSION 0.2.0 LANGUAGES CXX)

option(WALLFOLLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WALLFOLLOW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(WALLFOLLOW_FUZZ "Build the libFuzzer targets (clang; scripts/fuzz)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(GIF 5 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_path(STB_INCLUDE_DIR stb/stb_easy_font.h REQUIRED)

# Debian's box2d export only carries a NONE configuration.
set_target_properties(box2d::box2d PROPERTIES MAP_IMPORTED_CONFIG_RELEASE NONE
                                              MAP_IMPORTED_CONFIG_DEBUG NONE
                                              MAP_IMPORTED_CONFIG_RELWITHDEBINFO NONE)

add_library(wallfollow_warnings INTERFACE)
target_compile_options(wallfollow_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                     -Wconversion -Wno-sign-conversion
                                                     # GCC 12 false positive on std::string concatenation (PR 105329).
                                                     $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(WALLFOLLOW_SANITIZE OR WALLFOLLOW_FUZZ)
  target_compile_options(wallfollow_warnings INTERFACE -fsanitize=address,undefined
                                                       -fno-omit-frame-pointer)
  target_link_options(wallfollow_warnings INTERFACE -fsanitize=address,undefined)
endif()
# A sanitizer build compiles at -O1 with line tables only (after the build type's flags, so these
# win): reports still name file:line, and the build takes about a third of -O2 -g's time. Drivers
# (the test programs and the CLIs, target property WALLFOLLOW_DRIVER) compile at -O0: they call into
# the libraries, which do the work, and -O0 halves their build (the tests ran as fast).
if(WALLFOLLOW_SANITIZE)
  target_compile_options(wallfollow_warnings
                         INTERFACE $<IF:$<BOOL:$<TARGET_PROPERTY:WALLFOLLOW_DRIVER>>,-O0,-O1> -g1)
endif()
if(WALLFOLLOW_FUZZ)
  # Coverage for libFuzzer in every library; the targets link the fuzzer itself.
  target_compile_options(wallfollow_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The layers, each a library that links only what it uses (see README "Layout"):
#   core      maps and their loaders, the wall index, Box2D world, LiDAR, perception, the env
#   learning  Q-tables, learning rules, the trainer, evaluation, generated courses and suites
#   io        configuration, sweep planning, the run store and whole experiments
#   figures   the report's figures; the only code that sees OpenGL (loaded with dlopen)
function(wallfollow_library name)
  add_library(wallfollow_${name} ${ARGN})
  add_library(wallfollow::${name} ALIAS wallfollow_${name})
  set_target_properties(wallfollow_${name} PROPERTIES EXPORT_NAME ${name}
                                                      POSITION_INDEPENDENT_CODE ON)
  target_compile_features(wallfollow_${name} PUBLIC cxx_std_20)
  target_include_directories(wallfollow_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(wallfollow_${name} PRIVATE $<BUILD_INTERFACE:wallfollow_warnings>)
  target_compile_definitions(wallfollow_${name} PRIVATE WALLFOLLOW_VERSION="${PROJECT_VERSION}")
  # errno from sqrt is never read; without it the LiDAR kernels vectorise. Results are unchanged.
  target_compile_options(wallfollow_${name} PRIVATE -fno-math-errno)
endfunction()

wallfollow_library(core
  src/core/despeckle.cpp
  src/core/env.cpp
  src/core/env_set.cpp
  src/core/error.cpp
  src/core/grid_boundary.cpp
  src/core/grid_import.cpp
  src/core/image.cpp
  src/core/io.cpp
  src/core/lidar.cpp
  src/core/map.cpp
  src/core/map_image.cpp
  src/core/map_yaml.cpp
  src/core/parallel.cpp
  src/core/perception.cpp
  src/core/reference_caster.cpp
  src/core/ros_map.cpp
  src/core/scenes.cpp
  src/core/spaces.cpp
  src/core/task_check.cpp
  src/core/text.cpp
  src/core/vec_env.cpp
  src/core/visible_sets.cpp
  src/core/wall_index.cpp
  src/core/ziggurat.cpp
  src/core/world.cpp
)
# The caster's entry points start on a cache line, so that where the linker puts them does not move
# their loops across fetch boundaries (a 3 % difference in scan time otherwise, layout alone).
set_source_files_properties(src/core/lidar.cpp PROPERTIES COMPILE_OPTIONS -falign-functions=64)
target_link_libraries(wallfollow_core PRIVATE box2d::box2d Eigen3::Eigen yaml-cpp PNG::PNG
                                              Threads::Threads)

wallfollow_library(learning
  src/learning/controller.cpp
  src/learning/course_gen.cpp
  src/learning/episode_start.cpp
  src/learning/evaluate.cpp
  src/learning/learner.cpp
  src/learning/qtable.cpp
  src/learning/repair.cpp
  src/learning/stats.cpp
  src/learning/suite.cpp
  src/learning/start_suggest.cpp
  src/learning/trainer.cpp
  src/learning/world_tally.cpp
)
target_link_libraries(wallfollow_learning PUBLIC wallfollow_core
                                          PRIVATE nlohmann_json::nlohmann_json)

wallfollow_library(io
  src/io/config_schema.cpp
  src/io/config_validate.cpp
  src/io/config_values.cpp
  src/io/config_yaml.cpp
  src/io/experiment.cpp
  src/io/policy.cpp
  src/io/presets.cpp
  src/io/robot_profile.cpp
  src/io/run_folder.cpp
  src/io/shard_merge.cpp
  src/io/sweep.cpp
  src/io/sweep_summary.cpp
)
target_link_libraries(wallfollow_io PUBLIC wallfollow_learning
                                    PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

# The plotting code (every file that draws), apart from the recorders and the render back end.
set(WALLFOLLOW_PLOT_SOURCES
  src/figures/plot.cpp
  src/figures/reward_figure.cpp
  src/figures/curve_figure.cpp
  src/figures/qtable_figure.cpp
  src/figures/heatmap_figure.cpp
  src/figures/trajectory_figure.cpp
  src/figures/animation.cpp
  src/figures/map_figure.cpp
)
wallfollow_library(figures
  ${WALLFOLLOW_PLOT_SOURCES}
  src/figures/recorder.cpp
  src/figures/render/gif.cpp
  src/figures/render/osmesa_canvas.cpp
)
# OSMesa is loaded with dlopen at run time (src/figures/render/osmesa_canvas.cpp); only its headers are
# needed here.
target_include_directories(wallfollow_figures PRIVATE ${STB_INCLUDE_DIR} ${OSMESA_INCLUDE_DIRS})
target_link_libraries(wallfollow_figures PUBLIC wallfollow_learning PRIVATE GIF::GIF ${CMAKE_DL_LIBS})
# Plotting mixes int pixel counts and float coordinates everywhere; the conversions are intended.
set_source_files_properties(${WALLFOLLOW_PLOT_SOURCES} PROPERTIES COMPILE_OPTIONS -Wno-conversion)

# The shipped maps, beside the programs in the build tree as in an installed prefix
# (<bin>/share/wallfollow/maps and <prefix>/share/wallfollow/maps); programs look there.
set(WALLFOLLOW_MAPS largemaze.yaml straight.yaml inside_corner.yaml outside_corner.yaml
                    i_turn.yaml u_turn.yaml turtlebot3_world.yaml)
foreach(map IN LISTS WALLFOLLOW_MAPS)
  configure_file(maps/${map} ${CMAKE_BINARY_DIR}/share/wallfollow/maps/${map} COPYONLY)
  install(FILES maps/${map} DESTINATION ${CMAKE_INSTALL_DATADIR}/wallfollow/maps)
endforeach()

# The programs: flag parsing and calls into the libraries.
set(WALLFOLLOW_PROGRAMS train eval bench gen map)
foreach(app IN LISTS WALLFOLLOW_PROGRAMS)
  add_executable(wallfollow-${app} apps/wallfollow_${app}.cpp)
  target_link_libraries(wallfollow-${app} PRIVATE wallfollow_io wallfollow_figures
                                                  wallfollow_warnings)
  target_compile_definitions(wallfollow-${app} PRIVATE WALLFOLLOW_VERSION="${PROJECT_VERSION}")
  set_target_properties(wallfollow-${app} PROPERTIES WALLFOLLOW_DRIVER ON)
endforeach()
target_sources(wallfollow-bench PRIVATE apps/bench/census.cpp apps/bench/lidar.cpp
                                        apps/bench/training.cpp)
target_link_libraries(wallfollow-bench PRIVATE nlohmann_json::nlohmann_json)

# A study tool, built beside the programs and not installed: whether any action sequence or table
# can pass given courses (docs/learning-study.md, "Is the 1.5x speed set feasible?").
add_executable(action-search tools/action_search.cpp)
target_link_libraries(action-search PRIVATE wallfollow_io wallfollow_warnings)

install(TARGETS wallfollow_core wallfollow_learning wallfollow_io wallfollow_figures
        EXPORT wallfollowTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS wallfollow-train wallfollow-eval wallfollow-bench wallfollow-gen wallfollow-map
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/wallfollow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT wallfollowTargets NAMESPACE wallfollow::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wallfollow)
configure_package_config_file(cmake/wallfollowConfig.cmake.in
  ${CMAKE_BINARY_DIR}/wallfollowConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wallfollow)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/wallfollowConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/wallfollowConfig.cmake
              ${CMAKE_BINARY_DIR}/wallfollowConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wallfollow)

if(WALLFOLLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Python bindings (pybind11): wallfollow._core beside a copy of the pure-Python package and the
# maps in <build>/python, for the system Python that has numpy (Debian's python3-numpy). Under
# pip (scikit-build-core, pyproject.toml) the Python is the one running pip, pybind11 comes from
# PyPI, and the "python" install component is the wheel: _core and the maps in wallfollow/.
option(WALLFOLLOW_BUILD_PYTHON "Build the Python bindings when pybind11 is found" ON)
if(WALLFOLLOW_BUILD_PYTHON)
  if(NOT Python_EXECUTABLE AND NOT SKBUILD AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  if(SKBUILD AND Python_FOUND)
    # The pybind11 that pip installed into the build environment, before any system copy.
    execute_process(COMMAND ${Python_EXECUTABLE} -m pybind11 --cmakedir
                    OUTPUT_VARIABLE pybind11_pip_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE pybind11_pip_result ERROR_QUIET)
    if(pybind11_pip_result EQUAL 0)
      set(pybind11_DIR ${pybind11_pip_dir})
    endif()
  endif()
  find_package(pybind11 CONFIG)
endif()
if(SKBUILD AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "pip install needs Python's development headers and pybind11")
endif()
if(WALLFOLLOW_BUILD_PYTHON AND Python_FOUND AND pybind11_FOUND)
  pybind11_add_module(wallfollow_python python/src/bindings.cpp)
  target_link_libraries(wallfollow_python PRIVATE wallfollow_io)
  if(WALLFOLLOW_SANITIZE)
    # The bindings instrumented too; Python itself is not, so the tests preload the runtimes
    # (tests/python_test.sh).
    target_compile_options(wallfollow_python PRIVATE -fsanitize=address,undefined
                                                     -fno-omit-frame-pointer -O1 -g1)
    target_link_options(wallfollow_python PRIVATE -fsanitize=address,undefined)
  endif()
  set_target_properties(wallfollow_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/wallfollow)
  foreach(file __init__.py encoder.py gym.py policy.py robot.py)
    configure_file(python/wallfollow/${file} ${CMAKE_BINARY_DIR}/python/wallfollow/${file} COPYONLY)
  endforeach()
  foreach(map IN LISTS WALLFOLLOW_MAPS)
    configure_file(maps/${map} ${CMAKE_BINARY_DIR}/python/wallfollow/maps/${map} COPYONLY)
    install(FILES maps/${map} DESTINATION wallfollow/maps COMPONENT python EXCLUDE_FROM_ALL)
  endforeach()
  install(TARGETS wallfollow_python LIBRARY DESTINATION wallfollow COMPONENT python
          EXCLUDE_FROM_ALL)
  set(WALLFOLLOW_PYTHON_BUILT ON)
endif()
