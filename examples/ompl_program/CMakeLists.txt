# A project of its own that uses the installed btit package:
#   cmake -S examples/ompl_program -B build-example -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.22)
project(btit_ompl_program LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(btit 0.3 CONFIG REQUIRED)

add_executable(ompl_program main.cpp)
target_link_libraries(ompl_program PRIVATE btit::btit)
