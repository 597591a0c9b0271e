# Libraries. Sources are picked up per module directory so that adding a
# translation unit needs no edit here; CONFIGURE_DEPENDS re-globs on build.

# Private headers live next to their sources (lib/src/<module>/) and are
# reachable only from within the library.
function(spherecover_module name)
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cc")
  add_library(spherecover_${name} ${_srcs})
  add_library(spherecover::${name} ALIAS spherecover_${name})
  # Versioned SONAMEs: while the major version is 0 every minor version may
  # change the ABI, so the SONAME carries major.minor (libspherecover_core.so.0.2)
  # and a program linked against 0.2 never loads a 0.3 library.
  # SPHERECOVER_UNITY_LIB (CMakeLists.txt): four files to a batch.
  set_target_properties(spherecover_${name} PROPERTIES EXPORT_NAME ${name}
                        UNITY_BUILD ${SPHERECOVER_UNITY_LIB} UNITY_BUILD_BATCH_SIZE 4
                        OUTPUT_NAME spherecover_${name} POSITION_INDEPENDENT_CODE ON
                        VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(spherecover_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(spherecover_${name} PRIVATE ${SPHERECOVER_WARNINGS})
  target_compile_features(spherecover_${name} PUBLIC cxx_std_17)
  install(TARGETS spherecover_${name} EXPORT spherecoverTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

spherecover_module(core)
target_link_libraries(spherecover_core PUBLIC Eigen3::Eigen PRIVATE PkgConfig::GMPXX nlohmann_json::nlohmann_json
  ${CMAKE_DL_LIBS})
target_compile_definitions(spherecover_core PRIVATE
  SPHERECOVER_SOURCE_DATA_DIR="${SPHERECOVER_SOURCE_DATA_DIR}"
  SPHERECOVER_INSTALL_DATA_DIR="${SPHERECOVER_INSTALL_DATA_DIR}"
  SPHERECOVER_VERSION="${PROJECT_VERSION}")

spherecover_module(lattice)
target_link_libraries(spherecover_lattice PUBLIC spherecover::core
  PRIVATE PkgConfig::GMPXX nlohmann_json::nlohmann_json ${CDD_GMP_LIBRARY})
target_include_directories(spherecover_lattice SYSTEM PRIVATE ${CDD_INCLUDE_DIR})
find_package(Ceres REQUIRED)
target_link_libraries(spherecover_lattice PRIVATE Ceres::ceres)

# cover: CGAL (exact 2-D/3-D certificates) stays in private translation units.
# Boost.Math (header-only, from CGAL's Boost) gives the incomplete beta
# function of the sampled count estimate (lattice_cover.cc).
find_package(CGAL REQUIRED)
# Where CGAL's headers are, for the test of their licences (tests/licence).
set(SPHERECOVER_CGAL_INCLUDE_DIRS "${CGAL_INCLUDE_DIRS}" CACHE INTERNAL "CGAL's include directories")
find_package(Boost 1.74 REQUIRED)
spherecover_module(cover)
target_link_libraries(spherecover_cover PUBLIC spherecover::lattice
  PRIVATE CGAL::CGAL Ceres::ceres nlohmann_json::nlohmann_json Boost::headers)

# mpc: the controller. Ceres (the OCP) stays in private translation units;
# the public headers need Eigen only, except the opt-in autodiff.h, which
# includes the header-only ceres/jet.h for the user's own dynamics.
# Boost.Odeint (header-only) integrates the true plant in simulation.cc.
spherecover_module(mpc)
target_link_libraries(spherecover_mpc PUBLIC spherecover::cover
  PRIVATE Ceres::ceres nlohmann_json::nlohmann_json Threads::Threads Boost::headers)

# autodiff: the public header mpc/autodiff.h includes ceres/jet.h (header-only),
# so a project that includes it needs Ceres' include directories, which no
# other public header needs. It is an interface target in an export set of
# its own, so find_package(spherecover) looks for Ceres only when the
# autodiff component is asked for (cmake/spherecoverConfig.cmake.in).
add_library(spherecover_autodiff INTERFACE)
add_library(spherecover::autodiff ALIAS spherecover_autodiff)
set_target_properties(spherecover_autodiff PROPERTIES EXPORT_NAME autodiff)
target_link_libraries(spherecover_autodiff INTERFACE spherecover::mpc Ceres::ceres)
install(TARGETS spherecover_autodiff EXPORT spherecoverAutodiffTargets)
