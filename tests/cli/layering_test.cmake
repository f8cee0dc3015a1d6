# Fails if a source folder includes what its layer may not (DEVELOPERS.md):
#   -DDIR=folder -DFORBID=regex -DWHAT="description"
# planner: no Box2D, no DDS; sim: no DDS; idl and clients: no simulation, no Box2D.
file(GLOB_RECURSE files ${DIR}/*.hpp ${DIR}/*.cpp ${DIR}/*.inl ${DIR}/*.c ${DIR}/*.h ${DIR}/CMakeLists.txt)
set(checked 0)
foreach(f ${files})
  file(STRINGS ${f} lines REGEX "${FORBID}")
  if(lines)
    message(FATAL_ERROR "${f} depends on ${WHAT}: ${lines}")
  endif()
  math(EXPR checked "${checked} + 1")
endforeach()
message(STATUS "${DIR}: no ${WHAT} (${checked} files checked)")
