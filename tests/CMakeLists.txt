# One GoogleTest executable per module, built from tests/<module>/*_test.cc.
# Tests find data through compile definitions, never relative paths.
include(GoogleTest)

# Per-test time limits. The sanitizer builds (docs/reliability.md, "Measured
# times") run the slowest tests 3 to 25 times slower than Release: the
# unicycle Monte Carlo took 862 s of a 900 s limit there before its test was
# shortened, so instrumented builds get twice the limit.
if(SPHERECOVER_SANITIZE)
  set(SPHERECOVER_TEST_TIMEOUT 1800)
else()
  set(SPHERECOVER_TEST_TIMEOUT 900)
endif()

function(spherecover_test_module module)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc")
  # The concurrency tests have their own executables (below).
  list(FILTER _srcs EXCLUDE REGEX "/(concurrency|async_plans)_test\\.cc$")
  if(NOT _srcs)
    return()
  endif()
  add_executable(${module}_tests ${_srcs})
  # SPHERECOVER_UNITY_TESTS (CMakeLists.txt): eight files to a batch.
  set_target_properties(${module}_tests PROPERTIES UNITY_BUILD ${SPHERECOVER_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE 8)
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_options(${module}_tests PRIVATE ${SPHERECOVER_WARNINGS})
  target_include_directories(${module}_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${module}_tests PRIVATE
    SPHERECOVER_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    SPHERECOVER_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}/tests"
    SPHERECOVER_BINARY="$<$<TARGET_EXISTS:spherecover>:$<TARGET_FILE:spherecover>>")
  # The sanitizer builds look for memory and UB errors, which the same code
  # paths show at smaller sizes: the slowest searches (the disk records of
  # refine_test and table_test) run a prefix of their cases there, and the
  # Release suite runs them all.
  if(SPHERECOVER_SANITIZE)
    target_compile_definitions(${module}_tests PRIVATE SPHERECOVER_INSTRUMENTED=1)
  endif()
  gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SPHERECOVER_TEST_TIMEOUT})
endfunction()

spherecover_test_module(core spherecover::core)
spherecover_test_module(lattice spherecover::lattice PkgConfig::GMPXX)
spherecover_test_module(cover spherecover::cover PkgConfig::GMPXX)  # GMP: clip_test.cc reads the exact cell data
spherecover_test_module(mpc spherecover::mpc)

# Many threads on shared decoders, indexes, covers and certifiers
# (tests/cover/concurrency_test.cc). Its own executable with the ctest label
# `concurrency`, which CI runs under ThreadSanitizer; it calls no Ceres code.
add_executable(concurrency_tests cover/concurrency_test.cc)
target_link_libraries(concurrency_tests PRIVATE spherecover::cover GTest::gtest_main)
target_compile_options(concurrency_tests PRIVATE ${SPHERECOVER_WARNINGS})
target_include_directories(concurrency_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(concurrency_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SPHERECOVER_TEST_TIMEOUT} LABELS concurrency)
# The controller's background plans (tests/mpc/async_plans_test.cc): its own
# executable so that the ThreadSanitizer stage builds it and the mpc library
# alone, not all of mpc_tests. Without the `concurrency` label: its
# AsyncPlansOcp test calls Ceres, which is not instrumented; the tsan stage
# selects AsyncPlansConcurrency.* by name.
add_executable(async_plans_tests mpc/async_plans_test.cc)
target_link_libraries(async_plans_tests PRIVATE spherecover::mpc GTest::gtest_main)
target_compile_options(async_plans_tests PRIVATE ${SPHERECOVER_WARNINGS})
target_include_directories(async_plans_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/tests)
gtest_discover_tests(async_plans_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${SPHERECOVER_TEST_TIMEOUT})
if(TARGET spherecover)
  spherecover_test_module(apps spherecover::lattice)
  if(TARGET apps_tests)
    add_dependencies(apps_tests spherecover)
  endif()
  # The examples beyond two dimensions (apps/examples/, examples_test.cc).
  if(TARGET apps_tests AND TARGET spherecover-example-unicycle AND TARGET spherecover-example-double-integrator)
    target_compile_definitions(apps_tests PRIVATE
      SPHERECOVER_EXAMPLE_UNICYCLE="$<TARGET_FILE:spherecover-example-unicycle>"
      SPHERECOVER_EXAMPLE_DOUBLE_INTEGRATOR="$<TARGET_FILE:spherecover-example-double-integrator>")
    add_dependencies(apps_tests spherecover-example-unicycle spherecover-example-double-integrator)
  endif()
endif()

# The licence fits the CGAL packages the project includes (README.md,
# "Licence"): reads the SPDX line of each CGAL header, in well under a second.
add_test(NAME licence_headers
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/licence/licence_headers_test.sh ${PROJECT_SOURCE_DIR}
                 ${SPHERECOVER_CGAL_INCLUDE_DIRS})

# The sources are formatted as .clang-format says (CONTRIBUTING.md, "Code
# style"): clang-format --dry-run over every .cc and .h, a few seconds.
add_test(NAME clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/tests/format/format_test.sh ${PROJECT_SOURCE_DIR})

# The installed package: cmake --install into a fresh prefix, then build and
# run examples/consumer against it (find_package(spherecover COMPONENTS ...)).
# Not in the sanitizer build: it tests the install rules and the CMake
# package, not memory or UB (the library functions its consumer calls are
# the C++ tests' own), and instrumented it took 72 s at commit 11c7d71.
if(TARGET spherecover AND NOT SPHERECOVER_SANITIZE)
  # With the bindings built, it also imports the installed Python package
  # from the prefix and runs tests/python against it.
  set(_install_py_args "")
  if(TARGET spherecover_python)
    set(_install_py_args ${SPHERECOVER_PYTHON_EXECUTABLE} ${SPHERECOVER_PYTHON_INSTALL_DIR})
  endif()
  add_test(NAME install_and_consume
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${_install_py_args})
  # COST: the script-driven tests are among the longest and come last in
  # the test order; on a clean clone (no cost data yet) ctest -j starts a
  # test with a higher COST first, so they run beside the rest instead of
  # after it (the tail of python_test_cover alone, 57 s instrumented, ended
  # the sanitize stage of the fresh-clone CI of 07093d4).
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 900 COST 300)
endif()

# The grid commands under MPI give the rows of a single process
# (tests/mpi/grid_identical_test.sh; issue 4). Needs spherecover-mpi and an
# mpirun (Debian's openmpi-bin).
if(TARGET spherecover AND TARGET spherecover-mpi)
  find_program(SPHERECOVER_MPIRUN NAMES mpirun mpiexec)
  if(SPHERECOVER_MPIRUN)
    # Instrumented, the grids are smaller (the script says which).
    set(_mpi_grid full)
    if(SPHERECOVER_SANITIZE)
      set(_mpi_grid instrumented)
    endif()
    add_test(NAME mpi_grid_identical
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/mpi/grid_identical_test.sh
                     $<TARGET_FILE:spherecover> $<TARGET_FILE:spherecover-mpi>
                     ${SPHERECOVER_MPIRUN} ${PROJECT_BINARY_DIR}/mpi-test ${_mpi_grid})
    set_tests_properties(mpi_grid_identical PROPERTIES TIMEOUT 600 LABELS mpi COST 300)
    if(SPHERECOVER_SANITIZE MATCHES "address")
      # Open MPI (Debian's, uninstrumented) does not free what MPI_Init
      # allocates, and unloads its plugins before LeakSanitizer runs, so
      # their frames cannot be named in tools/lsan.supp: measured, about
      # 120 KB in 3,350 allocations per rank, from libmpi, libopen-pal and
      # unloaded modules. Leak checking is off for this test alone; ASan's
      # memory-error checks stay on, and the same grid code is leak-checked
      # without MPI by the table and study CLI tests.
      set_property(TEST mpi_grid_identical APPEND PROPERTY ENVIRONMENT_MODIFICATION
                   "ASAN_OPTIONS=string_append::detect_leaks=0")
    endif()
  endif()
endif()

# Every shell command in README.md and docs/*.md (tests/docs/doc_commands_test.py
# says how a block may be skipped or shortened, always with a printed reason).
if(TARGET spherecover)
  find_program(SPHERECOVER_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(SPHERECOVER_PYTHON3)
    # In a sanitizer build the documented commands run instrumented, with
    # the doc-test directives "instrumented-*" (smaller workloads, and the
    # ASan runtime preloaded into python3; the script's docstring).
    set(_doc_args "")
    if(SPHERECOVER_SANITIZE)
      list(APPEND _doc_args --instrumented)
      if(SPHERECOVER_PYTHON_PRELOAD)
        list(APPEND _doc_args --preload ${SPHERECOVER_PYTHON_PRELOAD})
      endif()
    endif()
    add_test(NAME doc_commands
             COMMAND ${SPHERECOVER_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/docs/doc_commands_test.py
                     ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${_doc_args})
    # The longest single test, and one process: a high COST makes ctest -j
    # start it first, so that it runs beside the rest instead of after it.
    set_tests_properties(doc_commands PROPERTIES TIMEOUT ${SPHERECOVER_TEST_TIMEOUT} COST 10000 LABELS docs)
    # The result tables of docs/study.md are the output of their command on
    # the stored run (data/study).
    add_test(NAME doc_tables
             COMMAND ${SPHERECOVER_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/docs/doc_tables_test.py
                     ${PROJECT_SOURCE_DIR})
    set_tests_properties(doc_tables PROPERTIES TIMEOUT 60 LABELS docs)
  endif()
endif()

# The Python bindings (lib/python, issue 5): one ctest per tests/python/test_*.py
# file (unittest, so pytest is not needed to run them) and the paper example
# of examples/python at 5 horizons, headless.
if(TARGET spherecover_python)
  file(GLOB _py_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py")
  foreach(_py_test IN LISTS _py_tests)
    get_filename_component(_py_name ${_py_test} NAME_WE)
    list(APPEND _sc_python_tests python_${_py_name})
    add_test(NAME python_${_py_name}
             COMMAND ${SPHERECOVER_PYTHON_EXECUTABLE} -m unittest -v ${_py_name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${_py_name} PROPERTIES TIMEOUT 300 LABELS python
                         ENVIRONMENT "PYTHONPATH=${SPHERECOVER_PYTHONPATH};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # The longest of them start first (COST, as for install_and_consume).
  if(TEST python_test_cover)
    set_tests_properties(python_test_cover PROPERTIES COST 500)
  endif()
  add_test(NAME python_paper_example
           COMMAND ${SPHERECOVER_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/paper_example.py
                   --horizons 5 --out ${PROJECT_BINARY_DIR}/python_paper_example_fig3.png)
  set_tests_properties(python_paper_example PROPERTIES TIMEOUT 300 LABELS python COST 300
                       ENVIRONMENT "PYTHONPATH=${SPHERECOVER_PYTHONPATH};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  # The ```python blocks of README.md and docs/*.md, page by page in one
  # namespace each (tests/docs/python_snippets_test.py; its docstring gives
  # the doc-test directives it reads).
  list(APPEND _sc_python_tests python_snippets)
  add_test(NAME python_snippets
           COMMAND ${SPHERECOVER_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/python_snippets_test.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_snippets PROPERTIES TIMEOUT 300 LABELS "python;docs"
                       ENVIRONMENT "PYTHONPATH=${SPHERECOVER_PYTHONPATH};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  if(SPHERECOVER_PYTHON_PRELOAD)
    # AddressSanitizer build (lib/python/CMakeLists.txt): the interpreter is
    # not instrumented, so ASan's runtime must be loaded before it. Leak
    # checking is off for these tests: LeakSanitizer then reports the
    # interpreter's own allocations, which CPython does not free at exit
    # (measured: 208 KB in 218 allocations for test_tube.py alone), and
    # they cannot be told apart from the extension's by a suppression of
    # its frames (every stack passes through the interpreter). The library
    # functions that the bindings call are leak-checked by the C++ tests;
    # the pybind11 glue gets ASan's memory-error and UBSan's checks only.
    # SPHERECOVER_INSTRUMENTED: the Python tests then leave out their
    # longest workloads, whose library code the C++ tests run instrumented
    # (as the C++ tests' own definition of that name does).
    set_property(TEST ${_sc_python_tests} python_paper_example APPEND PROPERTY ENVIRONMENT_MODIFICATION
                 "LD_PRELOAD=set:${SPHERECOVER_PYTHON_PRELOAD}"
                 "ASAN_OPTIONS=string_append::detect_leaks=0"
                 "SPHERECOVER_INSTRUMENTED=set:1")
  endif()
endif()
