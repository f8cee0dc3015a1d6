add_subdirectory(draw)
add_subdirectory(sweep)
# Data generators: run by hand from the repository root; their output is committed.
add_executable(autodrone-paper-layouts paper_layouts.cpp)
target_link_libraries(autodrone-paper-layouts PRIVATE autodrone::planner autodrone_warnings)
add_executable(autodrone-make-scenarios make_scenarios.cpp)
target_link_libraries(autodrone-make-scenarios PRIVATE autodrone::planner ${STB_LIBRARY} autodrone_warnings)
