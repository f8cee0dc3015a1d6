# idl: the DDS types (compiled by idlc), the loopback configuration, and the
# small RAII wrapper over the Cyclone DDS C API that server and clients share.

idlc_generate(TARGET autodrone_idl_types FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/autodrone.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2.idl
  DEFAULT_EXTENSIBILITY appendable)

# The shipped configuration, compiled in: used when CYCLONEDDS_URI is unset.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds.xml AUTODRONE_LOOPBACK_XML)
configure_file(src/loopback_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp @ONLY)

add_library(autodrone_idl STATIC src/dds.cpp src/json.cpp src/ros2_msgs.cpp ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp)
add_library(autodrone::idl ALIAS autodrone_idl)
target_include_directories(autodrone_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The generated C is compiled once, into this library; its headers are public.
target_include_directories(autodrone_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(autodrone_idl PUBLIC CycloneDDS::ddsc nlohmann_json::nlohmann_json PRIVATE autodrone_idl_types autodrone_warnings)
target_compile_definitions(autodrone_idl PUBLIC AUTODRONE_DDS_CONFIG_FILE="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds.xml")
# Cyclone's DDS Security plugins (Debian installs them beside libddsc, in a folder of their own).
find_file(AUTODRONE_DDS_SECURITY_AUTH libdds_security_auth.so PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib /usr/local/lib REQUIRED)
get_filename_component(AUTODRONE_DDS_SECURITY_PLUGINS ${AUTODRONE_DDS_SECURITY_AUTH} DIRECTORY)
target_compile_definitions(autodrone_idl PRIVATE AUTODRONE_DDS_SECURITY_PLUGINS="${AUTODRONE_DDS_SECURITY_PLUGINS}")

# MCAP recordings (rosbag2, Foxglove): written and read without DDS, so that
# autodrone-render can read them too. CRCs from zlib.
find_package(ZLIB REQUIRED)
add_library(autodrone_mcap STATIC src/mcap.cpp)
add_library(autodrone::mcap ALIAS autodrone_mcap)
target_include_directories(autodrone_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(autodrone_mcap PRIVATE ZLIB::ZLIB autodrone_warnings)
