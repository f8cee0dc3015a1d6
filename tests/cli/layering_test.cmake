# Fails if any planner source includes Box2D or Cyclone DDS headers.
file(GLOB_RECURSE files ${DIR}/*.hpp ${DIR}/*.cpp ${DIR}/*.inl ${DIR}/CMakeLists.txt)
foreach(f ${files})
  file(STRINGS ${f} lines REGEX "(#include.*(box2d|dds/|dds\\.h))|box2d|CycloneDDS")
  if(lines)
    message(FATAL_ERROR "${f} depends on Box2D or DDS: ${lines}")
  endif()
endforeach()
message(STATUS "planner: Eigen only (${CMAKE_ARGC} checked)")
