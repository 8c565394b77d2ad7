# Installs the runtime component into a temporary prefix and imports the Python module from
# <prefix>/<SITE> (the directory docs/runtime.md "Python" names), not from the build tree.
# Variables: BUILD_DIR, PREFIX, SITE (RSC_PYTHON_INSTALL_DIR), PY.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} --component rsc_runtime
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${out}${err}")
endif()
file(GLOB mod ${PREFIX}/${SITE}/rsc_runtime*.so)
if(NOT mod)
  file(GLOB_RECURSE elsewhere ${PREFIX}/*rsc_runtime*.so)
  message(FATAL_ERROR "the module is not in ${PREFIX}/${SITE} (found: ${elsewhere})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PREFIX}/${SITE} ${PY} -c
  "import rsc_runtime, os; p = os.path.realpath(rsc_runtime.__file__); assert p.startswith(os.path.realpath('${PREFIX}')), p; print(rsc_runtime.version(), p)"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from the install prefix failed: ${out}${err}")
endif()
message("${out}")
