# Pictures: one drawing surface that writes SVG and PNG (stb), the charts of the
# bench programs and sweeps, and the picture of a run (map, tracks, events).
find_library(STB_LIBRARY stb REQUIRED)  # Debian's libstb-dev builds stb_image_write into libstb
add_library(autodrone_draw src/canvas.cpp src/plot.cpp src/run_picture.cpp)
add_library(autodrone::draw ALIAS autodrone_draw)
target_include_directories(autodrone_draw PUBLIC include)
target_link_libraries(autodrone_draw PRIVATE ${STB_LIBRARY} autodrone_warnings)
