# Data generators: run by hand from the repository root; their output is committed.
add_executable(autodrone-paper-layouts paper_layouts.cpp)
target_link_libraries(autodrone-paper-layouts PRIVATE autodrone::planner autodrone_warnings)
