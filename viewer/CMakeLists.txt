# The strategy viewer (docs/viewer.md): three.js + urdf-loader bundled by esbuild into one
# page template, build/viewer/rsc-viewer.html, which `rsc view` fills with a scene's data.
# Without Node.js only the viewer is disabled: `rsc view` says so and the browser test skips.
find_program(RSC_NODE node)
find_program(RSC_NPM npm)
set(RSC_VIEWER_TEMPLATE "" PARENT_SCOPE)
if(NOT RSC_NODE OR NOT RSC_NPM)
  message(STATUS "rsc viewer: Node.js (node and npm) not found: `rsc view` and the browser test are disabled "
                 "(install them with scripts/setup.sh and reconfigure)")
  if(RSC_BUILD_TESTS)
    enable_testing()
    add_test(NAME viewer.browser COMMAND sh -c "echo 'viewer.browser: SKIPPED: Node.js (node, npm) is not installed'; exit 77")
    set_tests_properties(viewer.browser PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  return()
endif()

set(template ${CMAKE_CURRENT_BINARY_DIR}/rsc-viewer.html)
file(GLOB viewer_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install-deps.sh
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "viewer: npm ci from package-lock.json"
  VERBATIM)
add_custom_command(
  OUTPUT ${template}
  COMMAND ${RSC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${template}
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${viewer_src}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "viewer: esbuild bundle into rsc-viewer.html"
  VERBATIM)
add_custom_target(rsc_viewer ALL DEPENDS ${template})
set(RSC_VIEWER_TEMPLATE ${template} PARENT_SCOPE)
install(FILES ${template} DESTINATION share/rsc)

if(RSC_BUILD_TESTS)
  enable_testing()
  # The page in a real browser: Debian's chromium driven by puppeteer-core (test/browser_test.mjs).
  # Under the sanitizers (a slow rsc, the same page) only arch: CI's time stays small.
  set(only)
  if(RSC_SANITIZE)
    set(only --only arch)
  endif()
  add_test(NAME viewer.browser
           COMMAND ${RSC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/browser_test.mjs --rsc $<TARGET_FILE:rsc>
                   --root ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/test-out ${only})
  set_tests_properties(viewer.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                       ENVIRONMENT "RSC_VIEWER_TEMPLATE=${template}")
endif()
