# server is the one place where sim and DDS meet (DDS arrives with issue 4).
add_executable(autodrone-server main.cpp report.cpp)
target_link_libraries(autodrone-server PRIVATE autodrone::sim nlohmann_json::nlohmann_json CLI11::CLI11 autodrone_warnings)
