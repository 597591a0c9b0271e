# spherecover-bench: Google Benchmark timings of the library's hot paths
# (closest-point decoding first). Not installed.
# Ipopt (Debian's coinor-libipopt-dev) is used here only, for the OCP
# comparison of mpc_bench.cc; the library never links it.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_executable(spherecover-bench lattice_bench.cc cover_bench.cc mpc_bench.cc)
target_link_libraries(spherecover-bench PRIVATE spherecover::cover spherecover::mpc benchmark::benchmark
  PkgConfig::IPOPT)
target_compile_options(spherecover-bench PRIVATE ${SPHERECOVER_WARNINGS})
# cover_bench.cc times the internal clip at an offset (lib/src/cover), whose
# exact data use GMP.
target_include_directories(spherecover-bench PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(spherecover-bench PRIVATE PkgConfig::GMPXX)
# mpc_bench.cc times the tests' cart-pole (tests/mpc/test_maps.h), so that the
# benchmark and the tests that check its plans run the same model.
target_include_directories(spherecover-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(spherecover-bench PROPERTIES OUTPUT_NAME spherecover-bench)
