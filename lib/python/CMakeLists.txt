# Python bindings (issue 5, docs/python.md): the `spherecover` package, a
# pure-python __init__.py (and plot.py, the matplotlib drawings) over the
# compiled extension `_spherecover`, built
# from two translation units with pybind11 and numpy.
#
# Optional: built only when Python 3 (with its headers and NumPy) and
# pybind11's CMake package are found (Debian: python3-dev python3-numpy
# pybind11-dev python3-pybind11). The interpreter defaults to /usr/bin/python3,
# Debian's, which has numpy and matplotlib; a pyenv or venv python earlier on
# PATH usually lacks them. Pass -DPython3_EXECUTABLE=... to use another.
# Sanitizer and fuzzing builds instrument every target of the project. The
# uninstrumented interpreter can load an instrumented extension only if the
# sanitizer runtime is loaded first, so an AddressSanitizer build (the
# sanitize stage of CI) builds the bindings and runs their tests with g++'s
# libasan (and libstdc++) in LD_PRELOAD (SPHERECOVER_PYTHON_PRELOAD, used by tests/). The
# ThreadSanitizer and fuzzing builds leave them out: those stages build and
# run only the concurrency tests and the fuzz targets.
if(SPHERECOVER_FUZZ OR (SPHERECOVER_SANITIZE AND NOT SPHERECOVER_SANITIZE MATCHES "address"))
  message(STATUS "spherecover: Python bindings skipped in a thread-sanitizer or fuzzing build")
  return()
endif()
set(SPHERECOVER_PYTHON_PRELOAD "" CACHE INTERNAL "Sanitizer runtime the Python tests preload")
if(SPHERECOVER_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    message(STATUS "spherecover: Python bindings skipped in a sanitizer build with ${CMAKE_CXX_COMPILER_ID} "
                   "(the preloaded runtime is g++'s libasan)")
    return()
  endif()
  # libstdc++ is preloaded with the runtime: python3 does not link it, so
  # without it ASan finds no real __cxa_throw to forward its interceptor to,
  # and the first C++ exception aborts ("CHECK failed: real___cxa_throw").
  set(_sc_preload "")
  foreach(_sc_lib libasan.so libstdc++.so)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_sc_lib}
                    OUTPUT_VARIABLE _sc_path OUTPUT_STRIP_TRAILING_WHITESPACE)
    # g++ prints the bare name when it has no such file.
    if(NOT IS_ABSOLUTE "${_sc_path}" OR NOT EXISTS "${_sc_path}")
      message(STATUS "spherecover: Python bindings skipped: ${CMAKE_CXX_COMPILER} has no ${_sc_lib} "
                     "to preload (got '${_sc_path}'; Debian: libasan8, libstdc++-12-dev)")
      return()
    endif()
    string(APPEND _sc_preload " ${_sc_path}")
  endforeach()
  string(STRIP "${_sc_preload}" _sc_preload)
  set(SPHERECOVER_PYTHON_PRELOAD "${_sc_preload}" CACHE INTERNAL "Sanitizer runtime the Python tests preload")
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the spherecover bindings")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  # pybind11's config uses the Python3 found above (its FindPython mode).
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "spherecover: Python bindings skipped (need Python 3 with headers and NumPy, and "
                 "pybind11's CMake package: Debian python3-dev python3-numpy pybind11-dev)")
  return()
endif()
message(STATUS "spherecover: Python bindings for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# NO_EXTRAS: no link-time optimisation (the link would take minutes on the
# project's two-core machines); visibility is set below instead.
pybind11_add_module(spherecover_python MODULE NO_EXTRAS
  spherecover_module.cc
  mpc_bindings.cc)
target_link_libraries(spherecover_python PRIVATE spherecover::mpc)
# pybind11, Python and Eigen come from imported targets, so their headers are
# SYSTEM includes and the project's warning flags apply to our code only.
target_compile_options(spherecover_python PRIVATE ${SPHERECOVER_WARNINGS})
set_target_properties(spherecover_python PROPERTIES
  OUTPUT_NAME _spherecover
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/spherecover)
# The package directory in the build tree: PYTHONPATH=<build>/lib/python. Its
# pure-Python modules are copied beside the extension.
set(_sc_py_modules __init__.py plot.py)
foreach(_sc_py IN LISTS _sc_py_modules)
  configure_file(spherecover/${_sc_py} ${CMAKE_CURRENT_BINARY_DIR}/spherecover/${_sc_py} COPYONLY)
endforeach()
set(SPHERECOVER_PYTHONPATH ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "PYTHONPATH of the built spherecover package")
set(SPHERECOVER_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "Interpreter of the spherecover bindings")

# Install: the package goes where the interpreter it was built for looks for
# packages under the install prefix. Debian's python3 reads
# <prefix>/lib/python3.X/dist-packages (its default scheme, posix_local, for
# /usr/local), other builds <prefix>/lib/python3.X/site-packages. Override with
# -DSPHERECOVER_PYTHON_INSTALL_DIR=<dir relative to the prefix>, then put
# <prefix>/<dir> on PYTHONPATH if it is not one of the interpreter's own.
if(Python3_SITEARCH MATCHES "dist-packages")
  set(_sc_py_leaf dist-packages)
else()
  set(_sc_py_leaf site-packages)
endif()
set(SPHERECOVER_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_sc_py_leaf}"
    CACHE STRING "Where (relative to the install prefix) the spherecover Python package is installed")
# The extension finds the installed libraries relative to itself, so the
# prefix stays relocatable (as for the programs, CMAKE_INSTALL_RPATH).
file(RELATIVE_PATH _sc_py_to_lib
     "/prefix/${SPHERECOVER_PYTHON_INSTALL_DIR}/spherecover" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(spherecover_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_sc_py_to_lib}")
install(TARGETS spherecover_python LIBRARY DESTINATION ${SPHERECOVER_PYTHON_INSTALL_DIR}/spherecover)
list(TRANSFORM _sc_py_modules PREPEND spherecover/)
install(FILES ${_sc_py_modules} DESTINATION ${SPHERECOVER_PYTHON_INSTALL_DIR}/spherecover)
