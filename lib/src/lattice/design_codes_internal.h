// Copyright 2026 The spherecover Authors.
// Private pieces of spherical_code.cc: the spherical codes taken from the
// minimal vectors of the Leech lattice, of BW16 and of K12, whose covering
// angles the design bound certifies (lattice/spherical_design.h), and the
// orthonormal coordinates of a hyperplane that they share with the simplex.
#ifndef SPHERECOVER_LATTICE_DESIGN_CODES_INTERNAL_H_
#define SPHERECOVER_LATTICE_DESIGN_CODES_INTERNAL_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace internal {

// What spherical_code.cc needs to describe one design code without
// building it: the single list of these codes' names, sizes and strengths.
struct DesignCodeSpec {
  const char* name;   // "Leech-min", "BW16-min", "K12-min", ...
  int dim;            // the dimension of the points' span
  std::int64_t size;  // the number of points
  int strength;       // t of the t-design (rechecked exactly by the tests)
  const char* what;   // the code in words, for its certificate
};

// Every design code, in a fixed order.
const std::vector<DesignCodeSpec>& DesignCodeSpecs();

// The entry named `name`, or nullptr.
const DesignCodeSpec* FindDesignCodeSpec(const std::string& name);

// The integer form of the code `name`; see DesignCodeIntegerForm. Throws
// InvalidArgumentError naming the known codes for any other name.
IntegerDesignCode DesignCodeIntegers(const std::string& name);

// The unit vectors of that code in its own orthonormal coordinates (R^dim),
// one per column, in the order of the integer form's points.
Eigen::MatrixXd DesignCodePoints(const std::string& name);

// A unit vector of R^dim far from every column of `points` (unit vectors):
// for the Leech minimal vectors the direction of a Golay dodecad (a norm-6
// Leech vector, at cos = 3/(2 sqrt 6) from its nearest minimal vectors);
// for the others the end of a fixed subgradient descent of max_u u.w.
Eigen::VectorXd DesignCodeHole(const std::string& name, const Eigen::MatrixXd& points);

// Points of R^m (columns) that lie in the hyperplane orthogonal to
// `normal`, in m - 1 orthonormal coordinates of that hyperplane: the
// Householder reflection taking normal / |normal| to e_m maps the
// hyperplane onto the first m - 1 coordinates, which are returned. The map
// is an isometry, so inner products (and the code's angles) are kept.
Eigen::MatrixXd HyperplaneCoordinates(const Eigen::VectorXd& normal, const Eigen::MatrixXd& points);

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_DESIGN_CODES_INTERNAL_H_
