# The libFuzzer targets (clang, ASan + UBSan): the fuzz preset builds them,
# `bash tools/autodrone.sh fuzz [SECONDS]` runs them. Seeds in corpus/<target>/,
# the scenario keys in scenario.dict; every crash found becomes a regression
# input in regressions/<target>/, run by ctest (fuzz.regressions).
set(fuzz_planner movingai_map ascii_grid scen polygon planner)
set(fuzz_sim scenario png_map)
add_custom_target(fuzz_all)
function(fuzz_target name)
  add_executable(fuzz-${name} ${name}_fuzz.cpp ${ARGN})
  target_link_options(fuzz-${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  add_dependencies(fuzz_all fuzz-${name})
endfunction()
foreach(t ${fuzz_planner})
  fuzz_target(${t})
  target_link_libraries(fuzz-${t} PRIVATE autodrone::planner)
endforeach()
foreach(t ${fuzz_sim})
  fuzz_target(${t})
  target_include_directories(fuzz-${t} PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
  target_link_libraries(fuzz-${t} PRIVATE autodrone::sim)
endforeach()
# Requests are decoded by the server: its decoder, the DDS types, and a world to hand them to.
fuzz_target(request ${PROJECT_SOURCE_DIR}/server/requests.cpp)
target_include_directories(fuzz-request PRIVATE ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(fuzz-request PRIVATE autodrone::sim autodrone::idl)
