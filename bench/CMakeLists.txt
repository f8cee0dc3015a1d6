add_executable(autodrone-bench-planner planner_bench.cpp)
target_link_libraries(autodrone-bench-planner PRIVATE autodrone::planner autodrone::draw CLI11::CLI11 autodrone_warnings)
target_compile_definitions(autodrone-bench-planner PRIVATE AUTODRONE_MAPS_DIR="${PROJECT_SOURCE_DIR}/scenarios/maps")
# The sim bench also steps raw Box2D beside each run (its ceiling), so it links Box2D itself.
find_package(box2d REQUIRED)
add_executable(autodrone-bench-sim sim_bench.cpp)
target_link_libraries(autodrone-bench-sim PRIVATE autodrone::sim autodrone::draw box2d::box2d CLI11::CLI11 autodrone_warnings)
# Streaming: links only the DDS side; runs the server and the city generator as processes.
add_executable(autodrone-bench-dds dds_bench.cpp)
target_link_libraries(autodrone-bench-dds PRIVATE autodrone::idl autodrone::draw CLI11::CLI11 autodrone_warnings)
target_compile_definitions(autodrone-bench-dds PRIVATE AUTODRONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(autodrone-bench-dds autodrone-server autodrone-bench-sim)
# Memory per drone: links only the sim.
add_executable(autodrone-bench-memory memory_bench.cpp)
target_link_libraries(autodrone-bench-memory PRIVATE autodrone::sim CLI11::CLI11 autodrone_warnings)
# The paper's 3D methods side by side: links only the sim.
add_executable(autodrone-bench-altitude altitude_bench.cpp)
target_link_libraries(autodrone-bench-altitude PRIVATE autodrone::sim CLI11::CLI11 autodrone_warnings)
target_compile_definitions(autodrone-bench-altitude PRIVATE AUTODRONE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
# The order journal: write cost per sync policy, and the replay of a resume.
add_executable(autodrone-bench-journal journal_bench.cpp)
target_link_libraries(autodrone-bench-journal PRIVATE autodrone_server_core CLI11::CLI11 autodrone_warnings)
# Soak: the city over many simulated hours; memory and descriptors of the server sampled.
add_executable(autodrone-bench-soak soak_bench.cpp)
target_link_libraries(autodrone-bench-soak PRIVATE autodrone::idl autodrone::draw yaml-cpp CLI11::CLI11 autodrone_warnings)
target_compile_definitions(autodrone-bench-soak PRIVATE AUTODRONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(autodrone-bench-soak autodrone-server autodrone-echo)
