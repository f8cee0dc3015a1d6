# Clients: each links only the DDS types and wrapper (autodrone::idl) and DDS.
foreach(client echo order ctl record replay top)
  add_executable(autodrone-${client} ${client}.cpp)
  target_link_libraries(autodrone-${client} PRIVATE autodrone::idl CLI11::CLI11 autodrone_warnings)
endforeach()
# Recordings in MCAP as well as JSON lines.
target_link_libraries(autodrone-record PRIVATE autodrone::mcap)
target_link_libraries(autodrone-replay PRIVATE autodrone::mcap)

# The live view: a client like the others, plus Boost.Beast for its page and
# WebSocket on 127.0.0.1; the page's files are compiled in.
find_package(Boost 1.74 REQUIRED)
set(view_files index.html view.js view.css)
list(TRANSFORM view_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/view/www/ OUTPUT_VARIABLE view_paths)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/view/www "-DFILES=${view_files}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
  DEPENDS ${view_paths} ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
  COMMENT "Embedding the view's page" VERBATIM)
add_library(autodrone_view_web STATIC view/web_server.cpp view/frame.cpp)
target_include_directories(autodrone_view_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/view)
target_link_libraries(autodrone_view_web PUBLIC Boost::headers PRIVATE autodrone_warnings)
# GCC 12's false positive on boost::optional inside Beast 1.74's HTTP parser (see tests/CMakeLists.txt).
target_compile_options(autodrone_view_web PRIVATE -Wno-maybe-uninitialized)
find_package(Threads REQUIRED)
target_link_libraries(autodrone_view_web PUBLIC Threads::Threads)
add_executable(autodrone-view view/view.cpp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
target_include_directories(autodrone-view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/view)
target_link_libraries(autodrone-view PRIVATE autodrone_view_web autodrone::idl CLI11::CLI11 autodrone_warnings)
