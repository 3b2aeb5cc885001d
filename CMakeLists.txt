cmake_minimum_required(VERSION 3.22)
project(btit VERSION 0.1.0 DESCRIPTION "Bidirectional Tight Informed Trees and baselines for kinodynamic planning" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BTIT_WERROR "Treat warnings as errors" OFF)
add_compile_options(-Wall -Wextra)
if(BTIT_WERROR)
  add_compile_options(-Werror)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/build.sh --sanitize, into
# build-sanitize/). Every report is fatal: UBSan does not recover, ASan halts on the first error
# (tests/sanitizer.env sets the runtime options). Under ASan Eigen stops assuming that malloc
# aligns, so Eigen objects allocated in btit (instrumented) and freed inside Debian's libompl
# (uninstrumented) would be reported as bad frees: EIGEN_MALLOC_ALREADY_ALIGNED=1 makes both
# sides agree (docs/ARCHITECTURE.md, "Sanitizer builds"). -O1 (after Release's -O3, so it wins)
# keeps the instrumented build and its stack traces affordable on a small machine.
option(BTIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BTIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -O1 -fno-omit-frame-pointer -g1 -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# Third-party headers are included as SYSTEM so that their warnings do not hide ours.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark REQUIRED)
find_package(GTest REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

# OMPL 1.5.2 ships no imported target: wrap its variables once.
add_library(btit_ompl INTERFACE)
target_include_directories(btit_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(btit_ompl INTERFACE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system)

enable_testing()

add_subdirectory(common)
add_subdirectory(dynamics)
add_subdirectory(environments)
add_subdirectory(algorithms/btitstar)
add_subdirectory(algorithms/eitstar)
add_subdirectory(algorithms)
add_subdirectory(algorithms/planners)
add_subdirectory(experiments)
add_subdirectory(tests)
