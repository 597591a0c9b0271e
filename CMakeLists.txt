cmake_minimum_required(VERSION 3.22)
project(spherecover VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Ball covers from the best known covering lattices, for robust MPC")

# Everything here is C++17; Eigen is the only dependency a user of the public
# headers sees. CGAL, Ceres, SuiteSparse and cddlib are linked PRIVATE.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Shared libraries, so that a controller linking spherecover::mpc needs none
# of the private dependencies (CGAL, Ceres, cddlib) at build time.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(SPHERECOVER_WERROR "Treat warnings in the project's own code as errors" OFF)
option(SPHERECOVER_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SPHERECOVER_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(SPHERECOVER_BUILD_APPS "Build the spherecover program" ${PROJECT_IS_TOP_LEVEL})
# The test files of one module compile in batches of eight (a unity build):
# each batch parses the headers and instantiates the library's templates
# once, which cut the instrumented compile of four tests/mpc files from 60 s
# to 41 s (docs/reliability.md, "CI's time budget"). Each test file keeps its helpers
# in a namespace named after the file, so that files of a batch never clash.
# OFF compiles each file alone (quicker to rebuild after editing one test).
option(SPHERECOVER_UNITY_TESTS "Compile the test files of a module in batches (unity build)" ON)
# The library's sources compile four to a batch as well (each module's
# headers, Eigen's and CGAL's templates parsed once per batch): the
# instrumented library took 413 s of compile time against 562 s file by file
# (2 cores, ASan+UBSan), and CI compiles it in four configurations (Release,
# ASan+UBSan, TSan, the fuzzers). A source file therefore keeps its
# file-local helpers under names no other file of its module uses
# (CONTRIBUTING.md, "Layout and dependencies"). OFF compiles each file alone.
option(SPHERECOVER_UNITY_LIB "Compile the library's sources of a module in batches (unity build)" ON)
option(SPHERECOVER_PYTHON "Build the Python bindings (lib/python) when pybind11 and Python 3 with NumPy are found" ON)

set(SPHERECOVER_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wold-style-cast -Woverloaded-virtual)
if(SPHERECOVER_WERROR)
  list(APPEND SPHERECOVER_WARNINGS -Werror)
endif()

# Sanitizer and fuzzing builds (tools/run.sh sanitize|tsan|fuzz,
# docs/reliability.md). The flags are directory-wide compile and link options
# set before any target exists, so they reach every target the project
# defines (libraries, apps, tests, benchmarks) and nothing outside it; they
# are not part of the exported targets' usage requirements.
set(SPHERECOVER_SANITIZE "" CACHE STRING
    "Sanitizers for the project's own targets (-fsanitize= list, e.g. address,undefined or thread); empty for none")
option(SPHERECOVER_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies address,undefined)" OFF)
if(SPHERECOVER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPHERECOVER_FUZZ=ON needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14; "
                        "got ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(SPHERECOVER_SANITIZE)
    message(FATAL_ERROR "SPHERECOVER_FUZZ=ON already uses address,undefined; leave SPHERECOVER_SANITIZE empty")
  endif()
  # Libraries get the coverage instrumentation; only the fuzz targets link
  # the libFuzzer driver (-fsanitize=fuzzer, tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(SPHERECOVER_SANITIZE)
  add_compile_options(-fsanitize=${SPHERECOVER_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SPHERECOVER_SANITIZE})
  # g++ 12's -Wmaybe-uninitialized gives false positives inside libstdc++
  # (<regex>, std::function moves) when the sanitizers' instrumentation is
  # inlined at -O1; the plain builds keep the warning as an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND SPHERECOVER_WARNINGS -Wno-maybe-uninitialized)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
# cddlib (exact double-description vertex enumeration) has no CMake package in
# Debian; find its header and GMP-enabled library directly.
find_path(CDD_INCLUDE_DIR cdd.h PATH_SUFFIXES cddlib cdd REQUIRED)
find_library(CDD_GMP_LIBRARY NAMES cddgmp REQUIRED)

# Project data (catalog lattices) is found at run time through
# spherecover::DataDirectory(): $SPHERECOVER_DATA_DIR, then the install prefix,
# then the source tree this build came from.
set(SPHERECOVER_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
include(GNUInstallDirs)
# Installed programs and libraries find the libraries next to them, wherever
# the prefix is.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN")
set(SPHERECOVER_INSTALL_DATA_DIR "${CMAKE_INSTALL_FULL_DATADIR}/spherecover")

configure_file(lib/include/spherecover/core/version.h.in
               ${PROJECT_BINARY_DIR}/include/spherecover/core/version.h @ONLY)

add_subdirectory(lib)
if(SPHERECOVER_PYTHON)
  add_subdirectory(lib/python)  # skipped, with a status message, without pybind11
endif()
if(SPHERECOVER_BUILD_APPS)
  add_subdirectory(apps/spherecover)
  add_subdirectory(apps/examples)
endif()
if(SPHERECOVER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(apps/bench)
endif()
if(SPHERECOVER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# API reference (target docs, test doxygen_no_warnings; after enable_testing).
add_subdirectory(docs)
if(SPHERECOVER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install: headers, libraries, the program, the data and a CMake package.
include(CMakePackageConfigHelpers)
install(DIRECTORY lib/include/spherecover DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/spherecover/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spherecover/core)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/spherecover)
install(EXPORT spherecoverTargets NAMESPACE spherecover::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spherecover)
install(EXPORT spherecoverAutodiffTargets NAMESPACE spherecover::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spherecover)
configure_package_config_file(cmake/spherecoverConfig.cmake.in
  ${PROJECT_BINARY_DIR}/spherecoverConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spherecover)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/spherecoverConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/spherecoverConfig.cmake ${PROJECT_BINARY_DIR}/spherecoverConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/spherecover)
