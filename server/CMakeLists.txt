# server is the one place where sim and DDS meet.
add_executable(autodrone-server main.cpp session.cpp report.cpp dds_bridge.cpp requests.cpp phase_check.cpp)
target_link_libraries(autodrone-server PRIVATE autodrone::sim autodrone::idl autodrone::run_render nlohmann_json::nlohmann_json CLI11::CLI11 autodrone_warnings)
