add_executable(autodrone-plan plan_main.cpp)
target_link_libraries(autodrone-plan PRIVATE autodrone::planner nlohmann_json::nlohmann_json CLI11::CLI11 autodrone_warnings)
# Pictures of runs: shared by autodrone-render and the server's --render.
add_library(autodrone_run_render run_render.cpp)
add_library(autodrone::run_render ALIAS autodrone_run_render)
target_include_directories(autodrone_run_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autodrone_run_render PUBLIC autodrone::draw autodrone::sim nlohmann_json::nlohmann_json PRIVATE autodrone::mcap autodrone_warnings)
add_executable(autodrone-render render_main.cpp)
target_link_libraries(autodrone-render PRIVATE autodrone::run_render CLI11::CLI11 autodrone_warnings)
