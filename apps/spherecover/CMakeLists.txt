find_package(CLI11 REQUIRED)
# The subcommands, shared by `spherecover` and (when MPI is found)
# `spherecover-mpi`, which differ only in where grid rows are computed
# (grid_runner.h).
add_library(spherecover_commands STATIC
  lattice_commands.cc cover_commands.cc io_util.cc list_args.cc names.cc paper_example.cc table_commands.cc study_commands.cc
  grid_runner.cc)
target_link_libraries(spherecover_commands PUBLIC spherecover::mpc CLI11::CLI11 nlohmann_json::nlohmann_json)
# Compiled in batches like the library (SPHERECOVER_UNITY_LIB, CMakeLists.txt).
set_target_properties(spherecover_commands PROPERTIES UNITY_BUILD ${SPHERECOVER_UNITY_LIB} UNITY_BUILD_BATCH_SIZE 3)
target_compile_options(spherecover_commands PRIVATE ${SPHERECOVER_WARNINGS})
# core/json_internal.h: the study file is read like the library's files.
target_include_directories(spherecover_commands PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)

add_executable(spherecover main.cc)
target_link_libraries(spherecover PRIVATE spherecover_commands)
target_compile_options(spherecover PRIVATE ${SPHERECOVER_WARNINGS})
install(TARGETS spherecover RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# spherecover-mpi (Debian's OpenMPI: libopenmpi-dev, openmpi-bin): the grid
# commands over MPI ranks. Built when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(spherecover-mpi mpi_main.cc mpi_grid_runner.cc)
  target_link_libraries(spherecover-mpi PRIVATE spherecover_commands MPI::MPI_CXX)
  target_compile_options(spherecover-mpi PRIVATE ${SPHERECOVER_WARNINGS})
  install(TARGETS spherecover-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "spherecover: MPI not found; spherecover-mpi is not built")
endif()
