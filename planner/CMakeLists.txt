# The planner depends on Eigen only: no Box2D, no DDS (DEVELOPERS.md).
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
target_link_libraries(autodrone_planner PUBLIC Eigen3::Eigen PRIVATE autodrone_warnings)
