# API reference (docs/api.md): Doxygen over the installed headers.
#
#   cmake --build <build> --target docs     -> <build>/docs/api/html/index.html
#   ctest --test-dir <build> -R doxygen     -> fails on any Doxygen warning
#
# Doxygen is optional: without it there is neither the target nor the test.
# Graphviz is not used (HAVE_DOT = NO in Doxyfile.in). Off by default when
# spherecover is a subproject, so that its 'docs' target cannot clash.
option(SPHERECOVER_BUILD_DOCS "Add the 'docs' target (Doxygen API reference) and its test"
       ${PROJECT_IS_TOP_LEVEL})
if(NOT SPHERECOVER_BUILD_DOCS)
  return()
endif()
find_package(Doxygen 1.9)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no 'docs' target and no doxygen_no_warnings test")
  return()
endif()

# Everything Doxygen writes lives in the build tree.
set(SPHERECOVER_DOXYGEN_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/api")
set(SPHERECOVER_DOXYGEN_WARN_LOG "${CMAKE_CURRENT_BINARY_DIR}/doxygen-warnings.log")
set(SPHERECOVER_DOXYFILE "${CMAKE_CURRENT_BINARY_DIR}/Doxyfile")
configure_file(Doxyfile.in "${SPHERECOVER_DOXYFILE}" @ONLY)

# The inputs: every public header, the generated version.h and the main page.
file(GLOB_RECURSE _spherecover_public_headers CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/lib/include/spherecover/*.h")
set(_spherecover_docs_inputs ${_spherecover_public_headers}
    "${PROJECT_BINARY_DIR}/include/spherecover/core/version.h"
    "${CMAKE_CURRENT_SOURCE_DIR}/api_mainpage.md" "${SPHERECOVER_DOXYFILE}")

add_custom_command(
  OUTPUT "${SPHERECOVER_DOXYGEN_OUTPUT_DIR}/html/index.html"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${SPHERECOVER_DOXYGEN_OUTPUT_DIR}"
  COMMAND Doxygen::doxygen "${SPHERECOVER_DOXYFILE}"
  DEPENDS ${_spherecover_docs_inputs}
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  COMMENT "Doxygen: API reference in ${SPHERECOVER_DOXYGEN_OUTPUT_DIR}/html (warnings: ${SPHERECOVER_DOXYGEN_WARN_LOG})"
  VERBATIM)
add_custom_target(docs DEPENDS "${SPHERECOVER_DOXYGEN_OUTPUT_DIR}/html/index.html")

# The test runs Doxygen once more (about 5 s) and fails, printing the log,
# if it wrote any warning. Registered only where the top level enabled
# testing, i.e. after enable_testing() in CMakeLists.txt.
if(SPHERECOVER_BUILD_TESTS)
  add_test(NAME doxygen_no_warnings
           COMMAND ${CMAKE_COMMAND}
                   -DDOXYGEN=$<TARGET_FILE:Doxygen::doxygen>
                   -DDOXYFILE=${SPHERECOVER_DOXYFILE}
                   -DOUTPUT_DIR=${SPHERECOVER_DOXYGEN_OUTPUT_DIR}
                   -DWARN_LOG=${SPHERECOVER_DOXYGEN_WARN_LOG}
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/doxygen_check.cmake"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(doxygen_no_warnings PROPERTIES TIMEOUT 120 LABELS docs
                       RESOURCE_LOCK spherecover_doxygen)
endif()
