cmake_minimum_required(VERSION 3.22)
project(btit VERSION 0.3.0 DESCRIPTION "Bidirectional Tight Informed Trees and baselines for kinodynamic planning" LANGUAGES CXX)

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

# libFuzzer targets (scripts/fuzz.sh, into build-fuzz/; tests/fuzz/README.md): Debian's clang
# with coverage instrumentation for the fuzzer (fuzzer-no-link: only the fuzz executables link
# libFuzzer's main) and the same sanitizers and Eigen setting as BTIT_SANITIZE, every report
# fatal. Only the fuzz targets are meant to be built in such a tree.
option(BTIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(BTIT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BTIT_FUZZ needs clang (scripts/fuzz.sh uses clang++-14), got "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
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

# OMPL 1.5.2 ships no imported target: wrap its variables once. Only in the build tree: the
# installed package fills btit::btit_ompl from the consumer's own find_package(ompl)
# (cmake/btitConfig.cmake.in), so no path of this machine's OMPL is baked into the export.
add_library(btit_ompl INTERFACE)
target_include_directories(btit_ompl SYSTEM INTERFACE "$<BUILD_INTERFACE:${OMPL_INCLUDE_DIRS}>")
target_link_libraries(btit_ompl INTERFACE
  "$<BUILD_INTERFACE:${OMPL_LIBRARIES};Boost::serialization;Boost::filesystem;Boost::system>")

# Installation (README "btit in your own OMPL program"): libraries into lib/, headers into
# include/btit/ with their repository paths (btit's own includes such as
# "algorithms/planners/BTITstar.h" resolve against include/btit, which btit::btit puts on the
# include path beside include/ for <btit/btit.h>), the CMake package into lib/cmake/btit.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(BTIT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/btit)
set(BTIT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/btit)
install(TARGETS btit_ompl EXPORT btitTargets)

# Installs the headers of the calling directory (and of the relative subdirectories given)
# under include/btit/, at their path relative to the repository root.
function(btit_install_headers)
  file(RELATIVE_PATH here ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(sub . ${ARGN})
    file(GLOB headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/*.h)
    cmake_path(NORMAL_PATH sub)
    install(FILES ${headers} DESTINATION ${BTIT_INSTALL_INCLUDEDIR}/${here}/${sub})
  endforeach()
endfunction()

enable_testing()

add_subdirectory(common)
add_subdirectory(dynamics)
add_subdirectory(environments)
add_subdirectory(algorithms/btitstar)
add_subdirectory(algorithms/eitstar)
add_subdirectory(algorithms/recording)
add_subdirectory(algorithms)
add_subdirectory(algorithms/planners)

# btit::btit, the one target another project links: every btit library and the umbrella
# header <btit/btit.h> (include/btit/btit.h).
file(STRINGS include/btit/btit.h BTIT_HEADER_VERSION REGEX "kPackageVersion = ")
if(NOT BTIT_HEADER_VERSION MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/btit/btit.h: kPackageVersion must be \"${PROJECT_VERSION}\"")
endif()
add_library(btit_btit INTERFACE)
set_target_properties(btit_btit PROPERTIES EXPORT_NAME btit)
target_include_directories(btit_btit INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(btit_btit INTERFACE btit_algorithms btit_steering_verifier)
if(BTIT_SANITIZE)
  # Instrumented static libraries need the sanitizer runtimes wherever they are linked, so an
  # installed sanitizer build hands its link flags to every program that links btit::btit.
  target_link_options(btit_btit INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
add_library(btit::btit ALIAS btit_btit)
install(TARGETS btit_btit EXPORT btitTargets)
install(FILES include/btit/btit.h DESTINATION ${BTIT_INSTALL_INCLUDEDIR})
install(EXPORT btitTargets NAMESPACE btit:: DESTINATION ${BTIT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/btitConfig.cmake.in ${PROJECT_BINARY_DIR}/btitConfig.cmake
                              INSTALL_DESTINATION ${BTIT_INSTALL_CMAKEDIR})
# 0.x: a new minor version may change the interface, so only 0.3.* satisfies find_package(btit 0.3).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/btitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/btitConfig.cmake ${PROJECT_BINARY_DIR}/btitConfigVersion.cmake
        DESTINATION ${BTIT_INSTALL_CMAKEDIR})
add_subdirectory(experiments)

# The programs and what they read, so that a machine without the source tree (a cluster node)
# runs studies from the prefix alone: bin/btit and bin/btit_theorem1; under share/btit/ the
# experiment descriptors and the worlds at their repository paths (descriptors name their
# problems relative to themselves), the analysis scripts, and the Slurm scripts
# (experiments/README.md, "On a cluster").
install(TARGETS btit btit_theorem1 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(BTIT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/btit)
file(GLOB_RECURSE BTIT_INSTALL_DATA CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}
     experiments/*.json environments/*.json)
# Benchmark outputs, not inputs.
list(FILTER BTIT_INSTALL_DATA EXCLUDE REGEX "^experiments/bench/data/")
foreach(file ${BTIT_INSTALL_DATA})
  cmake_path(GET file PARENT_PATH folder)
  install(FILES ${file} DESTINATION ${BTIT_INSTALL_DATADIR}/${folder})
endforeach()
file(GLOB BTIT_INSTALL_ANALYSIS CONFIGURE_DEPENDS analysis/*.py)
install(PROGRAMS ${BTIT_INSTALL_ANALYSIS} DESTINATION ${BTIT_INSTALL_DATADIR}/analysis)
install(FILES analysis/sizing.json DESTINATION ${BTIT_INSTALL_DATADIR}/analysis)
install(PROGRAMS scripts/slurm.sh scripts/slurm-local.sh DESTINATION ${BTIT_INSTALL_DATADIR}/scripts)
add_subdirectory(tests)
