add_executable(autodrone-plan plan_main.cpp)
target_link_libraries(autodrone-plan PRIVATE autodrone::planner nlohmann_json::nlohmann_json CLI11::CLI11 autodrone_warnings)
