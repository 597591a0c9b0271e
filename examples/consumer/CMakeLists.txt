# A project that uses an installed spherecover:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-consumer && build-consumer/controller4d
cmake_minimum_required(VERSION 3.22)
project(spherecover_consumer LANGUAGES CXX)
# controller4d.cc includes spherecover/mpc/autodiff.h, which includes Ceres'
# header-only ceres/jet.h: the autodiff component finds Ceres for it.
find_package(spherecover 0.2 REQUIRED COMPONENTS lattice cover mpc autodiff)
add_executable(controller4d controller4d.cc)
target_link_libraries(controller4d PRIVATE spherecover::mpc spherecover::autodiff)
