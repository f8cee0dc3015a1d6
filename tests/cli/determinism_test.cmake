# The same scenario and seed give the same event log, byte for byte: two runs
# hash alike, and the hash equals the pinned golden one. A deliberate change of
# the simulation's behaviour changes GOLDEN here, in the same commit.
set(GOLDEN "af78f9a865352c8b284224d990430e8f8f7c05ed3d5d71025155abc2ce20908e")  # scenarios/delivery/small-city.yaml
file(MAKE_DIRECTORY ${WORK})
foreach(run a b)
  execute_process(COMMAND ${SERVER} --scenario ${SCENARIO} --no-dds --fast --until-done --quiet --events ${WORK}/${run}.jsonl
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "run ${run} exited ${rc}: ${out}${err}")
  endif()
  file(SHA256 ${WORK}/${run}.jsonl hash_${run})
endforeach()
if(NOT hash_a STREQUAL hash_b)
  message(FATAL_ERROR "two runs of ${SCENARIO} gave different event logs: ${hash_a} vs ${hash_b}")
endif()
if(NOT hash_a STREQUAL GOLDEN)
  message(FATAL_ERROR "the event log of ${SCENARIO} changed: sha256 ${hash_a}, pinned ${GOLDEN}. If the change is deliberate, pin the new hash in tests/cli/determinism_test.cmake.")
endif()
message(STATUS "event log sha256 ${hash_a}: two runs alike, equal to the pinned hash")
