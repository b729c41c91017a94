# ViSP (GPL) as a benchmark peer only, in a directory of its own:
# find_package(VISP) sets C++17 and adds -fopenmp -fPIC for the directory that
# calls it, and ViSP 3.5's headers do not compile as C++20
# (guide/dependencies.md §3.6). Built only when ViSP is installed
# (deploy/install-deps.sh --peer); nothing of vsplan links it.
find_package(VISP QUIET COMPONENTS visp_core visp_vs visp_robot visp_visual_features)
if(NOT VISP_FOUND)
  message(STATUS "ViSP not found: tests/bench/visp_peer is not built (deploy/install-deps.sh --peer)")
  return()
endif()
add_executable(vsplan_visp_peer_bench visp_peer_bench.cc)
set_target_properties(vsplan_visp_peer_bench PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(vsplan_visp_peer_bench PRIVATE ${VISP_LIBRARIES} benchmark::benchmark)
