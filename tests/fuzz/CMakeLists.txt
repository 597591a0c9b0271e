# libFuzzer targets for the file parsers (SPHERECOVER_FUZZ=ON, clang only;
# tools/run.sh fuzz runs each from a copy of corpus/<target>/). The project
# is compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt); only these executables link the libFuzzer driver.
set(_fuzzers lattice_json=lattice nebe_sloane=lattice cover_file=cover table_file=cover)
add_custom_target(fuzzers)
foreach(_entry IN LISTS _fuzzers)
  string(REPLACE "=" ";" _parts "${_entry}")
  list(GET _parts 0 _name)
  list(GET _parts 1 _lib)
  add_executable(${_name}_fuzzer ${_name}_fuzzer.cc)
  target_link_libraries(${_name}_fuzzer PRIVATE spherecover::${_lib})
  target_compile_options(${_name}_fuzzer PRIVATE ${SPHERECOVER_WARNINGS})
  target_link_options(${_name}_fuzzer PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${_name}_fuzzer)
endforeach()
