# expect_run(TOOL CODE PATTERN args...): runs TOOL with args and fails unless it
# exits with CODE and its stdout or stderr matches PATTERN.
function(expect_run tool code pattern)
  execute_process(COMMAND ${tool} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  get_filename_component(name ${tool} NAME)
  if(NOT rc EQUAL code)
    message(FATAL_ERROR "${name} ${ARGN}: exit ${rc}, expected ${code}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${pattern}")
    message(FATAL_ERROR "${name} ${ARGN}: output does not match '${pattern}'\nstdout: ${out}\nstderr: ${err}")
  endif()
endfunction()
