# A tiny project that uses an installed wallfollow, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(wallfollow_downstream LANGUAGES CXX)
find_package(wallfollow 0.2 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE wallfollow::core)
