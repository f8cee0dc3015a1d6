add_executable(autodrone-bench-planner planner_bench.cpp)
target_link_libraries(autodrone-bench-planner PRIVATE autodrone::planner CLI11::CLI11 autodrone_warnings)
target_compile_definitions(autodrone-bench-planner PRIVATE AUTODRONE_MAPS_DIR="${PROJECT_SOURCE_DIR}/scenarios/maps")
