# server is the one place where sim and DDS meet.
find_package(ZLIB REQUIRED)  # the journal checks its scenario by CRC-32
# The server's parts as a library, so that tests can drive them one by one.
add_library(autodrone_server_core STATIC session.cpp report.cpp dds_bridge.cpp requests.cpp phase_check.cpp journal.cpp resume.cpp)
target_include_directories(autodrone_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autodrone_server_core PUBLIC autodrone::sim autodrone::idl nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB autodrone_warnings)
add_executable(autodrone-server main.cpp)
target_link_libraries(autodrone-server PRIVATE autodrone_server_core autodrone::run_render CLI11::CLI11 autodrone_warnings)
