# The planner depends on Eigen only: no Box2D, no DDS (DEVELOPERS.md). (Threads:
# the standard library's, for warm_up's helper threads.)
find_package(Threads REQUIRED)
add_library(autodrone_planner
  src/grid.cpp
  src/visibility.cpp
  src/fast_planner.cpp
  src/paper_planner.cpp
  src/planner.cpp
  src/svg.cpp
  src/plane.cpp
  src/scen.cpp
)
add_library(autodrone::planner ALIAS autodrone_planner)
target_include_directories(autodrone_planner PUBLIC include PRIVATE src)
target_link_libraries(autodrone_planner PUBLIC Eigen3::Eigen PRIVATE Threads::Threads autodrone_warnings)
if(AUTODRONE_FUZZ)
  # No comparison tracing in the planner: its inputs are maps and points,
  # not magic values a traced comparison would help the fuzzer guess, and the
  # tracing callbacks were 44 % of a fuzz-planner execution. Edge coverage,
  # ASan and UBSan stay.
  target_compile_options(autodrone_planner PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()
