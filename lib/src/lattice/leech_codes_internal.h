// Copyright 2026 The spherecover Authors.
// Private pieces of spherical_code.cc: the spherical codes taken from the
// minimal vectors of the Leech lattice and of K12, whose covering angles the
// design bound certifies (lattice/spherical_design.h).
#ifndef SPHERECOVER_LATTICE_LEECH_CODES_INTERNAL_H_
#define SPHERECOVER_LATTICE_LEECH_CODES_INTERNAL_H_

#include <Eigen/Core>
#include <string>

#include "spherecover/lattice/spherical_code.h"

namespace spherecover {
namespace internal {

// The integer form of the code `name` ("Leech-min", "Leech-4600",
// "Leech-891", "Leech-552", "BW16-min", "K12-min"); see
// DesignCodeIntegerForm.
IntegerDesignCode LeechDesignCode(const std::string& name);

// The unit vectors of that code in its own orthonormal coordinates (R^dim),
// one per column, in the order of the integer form's points.
Eigen::MatrixXd LeechDesignCodePoints(const std::string& name);

// A unit vector of R^dim far from every column of `points` (unit vectors):
// for the Leech minimal vectors the direction of a Golay dodecad (a norm-6
// Leech vector, at cos = 3/(2 sqrt 6) from its nearest minimal vectors);
// for the others the end of a fixed subgradient descent of max_u u.w.
Eigen::VectorXd LeechDesignCodeHole(const std::string& name, const Eigen::MatrixXd& points);

}  // namespace internal
}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_LEECH_CODES_INTERNAL_H_
