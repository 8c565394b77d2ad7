# Writes the sample table and runs tests/runtime/test_python.py on it (PYTHONPATH is set by
# the caller). Variables: PY, SAMPLE, WORK, SRC.
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${SAMPLE} ${WORK}/sample.rstrat RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sample table not written")
endif()
execute_process(COMMAND ${PY} ${SRC}/tests/runtime/test_python.py ${WORK}/sample.rstrat
  ${SRC}/examples/controller/controller.py RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "test_python.py failed (${rc})")
endif()
