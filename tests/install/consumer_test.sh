#!/usr/bin/env bash
# Installs the build into a fresh prefix, builds examples/consumer against the
# installed CMake package, runs it, and checks that the installed program
# finds the installed data through the relocated prefix. Given a Python
# interpreter and the package's install directory (relative to the prefix),
# it also imports the installed Python package, from outside the source and
# build trees, and runs tests/python against it.
#   consumer_test.sh BUILD_DIR SOURCE_DIR [PYTHON PYTHON_INSTALL_DIR]
# Registered in uninstrumented builds only (tests/CMakeLists.txt).
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
python=${3:-}
pydir=${4:-}
work="$build/install-test"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" -j2 >/dev/null
# Versioned SONAMEs (lib/CMakeLists.txt): each installed library names
# major.minor, and the consumer records those names, not the bare .so.
soversion=$(sed -n 's/^project(spherecover VERSION \([0-9]*\.[0-9]*\)\..*/\1/p' "$src/CMakeLists.txt")
[ -n "$soversion" ] || { echo "consumer: no version in CMakeLists.txt"; exit 1; }
for m in core lattice cover mpc; do
  lib=$(ls "$work"/prefix/lib*/libspherecover_$m.so 2>/dev/null | head -1)
  [ -n "$lib" ] || { echo "consumer: libspherecover_$m.so not installed"; exit 1; }
  soname=$(readelf -d "$lib" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
  [ "$soname" = "libspherecover_$m.so.$soversion" ] ||
    { echo "consumer: libspherecover_$m.so has SONAME '$soname', not libspherecover_$m.so.$soversion"; exit 1; }
done
needed=$(readelf -d "$work/consumer/controller4d" | sed -n 's/.*(NEEDED).*\[\(libspherecover_.*\)\]/\1/p' | sort | tr '\n' ' ')
echo "controller4d needs: $needed"
echo "$needed" | grep -q "libspherecover_mpc.so.$soversion" || { echo "consumer: not linked to the versioned mpc library"; exit 1; }
# The component autodiff alone looks for Ceres (cmake/spherecoverConfig.cmake.in).
mkdir -p "$work/components"
cat > "$work/components/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.22)
project(components LANGUAGES CXX)
find_package(spherecover REQUIRED COMPONENTS mpc)
if(TARGET spherecover::autodiff OR DEFINED Ceres_FOUND)
  message(FATAL_ERROR "without the autodiff component: Ceres looked for, or spherecover::autodiff defined")
endif()
find_package(spherecover REQUIRED COMPONENTS mpc autodiff)
get_target_property(_links spherecover::autodiff INTERFACE_LINK_LIBRARIES)
if(NOT Ceres_FOUND OR NOT "Ceres::ceres" IN_LIST _links)
  message(FATAL_ERROR "with the autodiff component: Ceres_FOUND='${Ceres_FOUND}', links '${_links}'")
endif()
CMAKE
cmake -S "$work/components" -B "$work/components/build" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null ||
  { echo "consumer: the autodiff component is wrong"; exit 1; }
out=$("$work/consumer/controller4d")
echo "$out"
echo "$out" | grep -q "data in $work/prefix/share/spherecover" || { echo "consumer: data not found in the prefix"; exit 1; }
version=$("$work/prefix/bin/spherecover" --version)
echo "$version"
echo "$version" | grep -q "data: $work/prefix/share/spherecover" || { echo "spherecover: data not from the prefix"; exit 1; }
"$work/prefix/bin/spherecover" lattices --dim 3 >/dev/null

if [ -n "$python" ]; then
  site="$work/prefix/$pydir"
  [ -f "$site/spherecover/__init__.py" ] || { echo "python: no package in $site"; exit 1; }
  # Run from an empty directory with only the prefix on the path, so the
  # build tree's package cannot be the one imported.
  mkdir -p "$work/py-cwd"
  (cd "$work/py-cwd" && env -u SPHERECOVER_DATA_DIR PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 \
     "$python" - "$work/prefix" <<'PY'
import os, sys
import spherecover as sc
prefix = os.path.realpath(sys.argv[1])
where = os.path.realpath(sc.__file__)
assert where.startswith(prefix + os.sep), f"imported {where}, not from {prefix}"
data = os.path.realpath(sc.data_directory())
assert data == os.path.join(prefix, "share", "spherecover"), f"data from {data}"
cover = sc.lattice_cover(radius=2.0, eps=1.0, dim=4, lattice=sc.best_covering(4).name, placement="centered")
assert cover.count == len(cover.centers) > 0
print(f"python: spherecover {sc.__version__} from {where}; data {data}; "
      f"{sc.best_covering(4).name} covers B(2) in 4-D with {cover.count} balls of radius 1")
PY
  ) || { echo "python: the installed package failed"; exit 1; }
  (cd "$src/tests/python" && env -u SPHERECOVER_DATA_DIR PYTHONPATH="$site" PYTHONDONTWRITEBYTECODE=1 \
     "$python" -m unittest discover -q -s . -p "test_*.py") || { echo "python: tests/python failed against the installed package"; exit 1; }
fi
echo "consumer_test: ok"
