# Clients: each links only the DDS types and wrapper (autodrone::idl) and DDS.
foreach(client echo order ctl record replay top)
  add_executable(autodrone-${client} ${client}.cpp)
  target_link_libraries(autodrone-${client} PRIVATE autodrone::idl CLI11::CLI11 autodrone_warnings)
endforeach()
