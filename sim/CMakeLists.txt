# sim owns Box2D and uses the planner; it never includes DDS, and its public
# headers name no Box2D type. One room a file (docs/simulation.md): physics.cpp
# is the only one that includes Box2D.
find_package(box2d REQUIRED)
find_package(yaml-cpp REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # Debian's libstb-dev builds stb_image into libstb
add_library(autodrone_sim
  src/scenario.cpp
  src/map_image.cpp
  src/world.cpp
  src/state.cpp
  src/physics.cpp
  src/airspace.cpp
  src/energy.cpp
  src/events.cpp
  src/fleet.cpp
  src/flight.cpp
  src/metrics.cpp
  src/movers.cpp
  src/memory.cpp
  src/perception.cpp
  src/pilot.cpp
  src/traffic.cpp)
add_library(autodrone::sim ALIAS autodrone_sim)
target_include_directories(autodrone_sim PUBLIC include PRIVATE src)
target_link_libraries(autodrone_sim PUBLIC autodrone::planner PRIVATE box2d::box2d yaml-cpp nlohmann_json::nlohmann_json ${STB_LIBRARY} autodrone_warnings)
