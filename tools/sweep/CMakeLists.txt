# Parameter sweeps: a sweep file expanded into complete scenario files, run as
# local processes or as one Slurm job array, and collected into tables and plots.
add_library(autodrone_sweep src/sweep.cpp src/plan.cpp src/runner.cpp src/collect.cpp)
add_library(autodrone::sweep ALIAS autodrone_sweep)
target_include_directories(autodrone_sweep PUBLIC include)
target_link_libraries(autodrone_sweep PUBLIC nlohmann_json::nlohmann_json PRIVATE autodrone::sim autodrone::draw yaml-cpp autodrone_warnings)
add_executable(autodrone-sweep sweep_main.cpp)
target_link_libraries(autodrone-sweep PRIVATE autodrone::sweep CLI11::CLI11 autodrone_warnings)
