# ctest doxygen_no_warnings (docs/CMakeLists.txt): runs Doxygen on the
# configured Doxyfile and fails if it exits non-zero or writes anything to
# its warning log (WARN_LOGFILE), printing what it wrote.
#   cmake -DDOXYGEN=... -DDOXYFILE=... -DOUTPUT_DIR=... -DWARN_LOG=... -P doxygen_check.cmake
foreach(var DOXYGEN DOXYFILE OUTPUT_DIR WARN_LOG)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "doxygen_check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE "${WARN_LOG}")
file(MAKE_DIRECTORY "${OUTPUT_DIR}")
execute_process(COMMAND "${DOXYGEN}" "${DOXYFILE}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(log "")
if(EXISTS "${WARN_LOG}")
  file(READ "${WARN_LOG}" log)
endif()
# Warnings go to the log; anything on stderr (a broken Doxyfile) counts too.
string(STRIP "${log}${err}" problems)
if(NOT rc EQUAL 0 OR NOT problems STREQUAL "")
  string(REGEX MATCHALL "\n" lines "${problems}\n")
  list(LENGTH lines n)
  message("${problems}")
  message(FATAL_ERROR "doxygen_no_warnings: doxygen exited with ${rc} and wrote ${n} line(s) "
                      "of warnings (${WARN_LOG}); see above")
endif()
message(STATUS "doxygen_no_warnings: no warnings; reference in ${OUTPUT_DIR}/html/index.html")
