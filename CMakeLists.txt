cmake_minimum_required(VERSION 3.25)
project(wallfollow VERSION 0.1.0 LANGUAGES CXX)

option(WALLFOLLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(WALLFOLLOW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(box2d 2.4 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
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
                                                     -Wno-restrict)
if(WALLFOLLOW_SANITIZE)
  target_compile_options(wallfollow_warnings INTERFACE -fsanitize=address,undefined
                                                       -fno-omit-frame-pointer)
  target_link_options(wallfollow_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_library(wallfollow
  src/config.cpp
  src/controller.cpp
  src/course_gen.cpp
  src/env.cpp
  src/env_set.cpp
  src/error.cpp
  src/evaluate.cpp
  src/figures.cpp
  src/image.cpp
  src/io.cpp
  src/learner.cpp
  src/lidar.cpp
  src/map.cpp
  src/map_loader.cpp
  src/parallel.cpp
  src/perception.cpp
  src/qtable.cpp
  src/reference_caster.cpp
  src/render/osmesa_canvas.cpp
  src/suite.cpp
  src/sweep.cpp
  src/text.cpp
  src/trainer.cpp
  src/wall_index.cpp
  src/world.cpp
)
add_library(wallfollow::wallfollow ALIAS wallfollow)
target_compile_features(wallfollow PUBLIC cxx_std_20)
# OSMesa is loaded with dlopen at run time (src/render/osmesa_canvas.cpp); only its headers are
# needed here.
target_include_directories(wallfollow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${STB_INCLUDE_DIR} ${OSMESA_INCLUDE_DIRS})
target_link_libraries(wallfollow
  PUBLIC box2d::box2d Eigen3::Eigen Threads::Threads
  PRIVATE wallfollow_warnings yaml-cpp nlohmann_json::nlohmann_json PNG::PNG ${CMAKE_DL_LIBS})
target_compile_definitions(wallfollow PRIVATE WALLFOLLOW_VERSION="${PROJECT_VERSION}")
# Plotting mixes int pixel counts and float coordinates everywhere; the conversions are intended.
set_source_files_properties(src/figures.cpp PROPERTIES COMPILE_OPTIONS -Wno-conversion)
# errno from sqrt is never read; without it the LiDAR kernels vectorise. Results are unchanged.
target_compile_options(wallfollow PRIVATE -fno-math-errno)
set_target_properties(wallfollow PROPERTIES POSITION_INDEPENDENT_CODE ON)

foreach(app train eval bench gen)
  add_executable(wallfollow-${app} apps/wallfollow_${app}.cpp)
  target_link_libraries(wallfollow-${app} PRIVATE wallfollow wallfollow_warnings
                                                  nlohmann_json::nlohmann_json)
  target_compile_definitions(wallfollow-${app} PRIVATE WALLFOLLOW_VERSION="${PROJECT_VERSION}"
                                                     WALLFOLLOW_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endforeach()

if(WALLFOLLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
