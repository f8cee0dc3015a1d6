# sim owns Box2D and uses the planner; it never includes DDS, and its public
# headers name no Box2D type.
find_package(box2d REQUIRED)
find_package(yaml-cpp REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # Debian's libstb-dev builds stb_image into libstb
add_library(autodrone_sim src/scenario.cpp src/world.cpp)
add_library(autodrone::sim ALIAS autodrone_sim)
target_include_directories(autodrone_sim PUBLIC include PRIVATE src)
target_link_libraries(autodrone_sim PUBLIC autodrone::planner PRIVATE box2d::box2d yaml-cpp ${STB_LIBRARY} autodrone_warnings)
