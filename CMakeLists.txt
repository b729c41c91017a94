cmake_minimum_required(VERSION 3.25)
# C is enabled because Cyclone DDS's idlc_generate emits C sources (see deploy notes).
project(vsplan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSPLAN_WERROR "Treat warnings as errors (CI builds)" OFF)
option(VSPLAN_BUILD_TESTS "Build the tests" ON)
option(VSPLAN_BUILD_BENCHMARKS "Build the benchmark programs" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_library(vsplan_warnings INTERFACE)
target_compile_options(vsplan_warnings INTERFACE -Wall -Wextra $<$<BOOL:${VSPLAN_WERROR}>:-Werror>)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core calib3d ccalib)
find_package(nlohmann_json 3.11 REQUIRED)

add_subdirectory(core)
add_subdirectory(api)
add_subdirectory(clients)

if(VSPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
