# Benchmarks: bench_*.cpp, each its own Google Benchmark executable or bench command.

# Rendering: steady-state frame time and whole-process snapshot wall time against the floor.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_render ${CMAKE_CURRENT_SOURCE_DIR}/bench_render.cpp)
  target_link_libraries(bench_render PRIVATE dualgrasp_render benchmark::benchmark)
  target_compile_definitions(bench_render PRIVATE
    DUALGRASP_BINARY="${CMAKE_BINARY_DIR}/bin/dualgrasp"
    DUALGRASP_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus")
  add_dependencies(bench_render dualgrasp)
endif()

# bench_interference: exact pose checks (PoseChecker) vs FCL box/mesh collision queries on the
# same poses. Not a timed test; run build/bin/bench_interference [poses].
pkg_check_modules(FCL_BENCH REQUIRED IMPORTED_TARGET fcl)
add_executable(bench_interference ${CMAKE_CURRENT_SOURCE_DIR}/bench_interference.cpp)
target_link_libraries(bench_interference PRIVATE dualgrasp_core PkgConfig::FCL_BENCH)
target_compile_definitions(bench_interference PRIVATE
  DUALGRASP_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus")

# bench_viewer: steady-state frame times of `dualgrasp view` under X (orbit, hover, panels only,
# and while the planner runs). Not a timed test; run
# `xvfb-run -a -s "-screen 0 1920x1080x24" build/bin/bench_viewer [--frames N]` (docs/VIEWER.md).
add_executable(bench_viewer ${CMAKE_CURRENT_SOURCE_DIR}/bench_viewer.cpp)
target_compile_definitions(bench_viewer PRIVATE
  DUALGRASP_BINARY="${CMAKE_BINARY_DIR}/bin/dualgrasp"
  DUALGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DUALGRASP_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus")
target_link_libraries(bench_viewer PRIVATE dualgrasp_core)
add_dependencies(bench_viewer dualgrasp)
