// Copyright 2026 The spherecover Authors.
/// \file
/// The lattice catalog: the stored lattices of data/lattices and best_covering.
///
/// The catalog is defined in code (CatalogDefinition: which lattices, built
/// by which construction, with which covering-radius method) and stored as
/// one spherecover-lattice/1 file per lattice, written by
/// `spherecover generate-lattices`. At run time Catalog::Default() loads and
/// validates those files; a test regenerates them and compares.
///
/// Names: `Z<n>`, `A<n>`, `A<n>*`, `D<n>`, `D<n>*`, E6, E6*, E7, E7*, E8,
/// Leech, `Lambda<n>`, `Lambda<n>*`, `A<n>^<r>`, with aliases (hexagonal = A2*,
/// bcc = A3*, fcc = D3, Lambda24 = Leech). "best" means BestCovering(n).
#ifndef SPHERECOVER_LATTICE_CATALOG_H_
#define SPHERECOVER_LATTICE_CATALOG_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/lattice/covering_radius.h"
#include "spherecover/lattice/lattice.h"

namespace spherecover {

/// The thinnest lattice covering known in the literature for dimension n.
struct CoveringRecord {
  int dim = 0;  ///< n, 1..24
  /// Empty where this project could not obtain the published value.
  std::optional<double> thickness;
  std::string lattice;  ///< the record holder's name in its source
  /// Citation of the record (author, journal, year).
  std::string source;
};
/// Literature values, an independent oracle: never computed by this library.
/// Defined for 1 <= n <= 24.
CoveringRecord BestKnownCoveringRecord(int n);

/// How a catalog entry's covering radius is established.
enum class RadiusMethod {
  kVoronoi,     ///< exact, from the Voronoi cell (n <= 8, or cut to a Weyl chamber)
  kDelaunay,    ///< exact, from a Delaunay certificate (CertifyCoveringRadiusByDelaunay)
  kLiterature,  ///< closed form with citation, checked both ways
  kLowerBound,  ///< unknown: the best lower bound the adversarial search finds
  kUpperBound,  ///< a proven upper bound (literature_radius_squared, the proof
                ///< in source), checked against the adversarial search
};

/// One lattice of the catalog's definition: how to build it and how its
/// covering radius is established (BuildCatalogLattice).
struct CatalogEntry {
  std::string name;                              ///< catalog name; build() must return it
  std::function<Lattice()> build;                ///< the construction (constructions.h)
  RadiusMethod method = RadiusMethod::kVoronoi;  ///< how rho is established
  /// For kLiterature: the exact squared covering radius at the lattice's
  /// scale, a deep hole in natural coordinates, and the citation. For
  /// kUpperBound: the bound, no deep hole, and the proof.
  ///@{
  std::optional<Rational> literature_radius_squared;
  std::function<Eigen::VectorXd(const Lattice&)> literature_deep_hole;
  std::string source;
  ///@}
  /// False: certified, but BestCovering never returns it. The covering
  /// tables and the study (data/tables, data/study) hold counts of
  /// best_covering(n) per dimension, and making such a lattice the best
  /// changes every row of its dimension, whose recomputation takes hours
  /// (13-15 dimensions); until it is rerun the lattice stays an explicit
  /// choice (`--lattice A11^4`) and a candidate of the `fewest` ranking.
  bool best_covering_candidate = true;
  /// For kVoronoi: the cell cut to the Weyl chamber
  /// (ComputeVoronoiCellInWeylChamber), up to 21 dimensions, for the lattices
  /// that the permutations of the coordinates preserve (the Coxeter lattices
  /// A_n^r beyond 8 dimensions).
  bool weyl_chamber = false;
  /// For kDelaunay: DelaunayCertificateOptions::witness_perturbation, > 0
  /// where the Delaunay cells are not all simplices; the certificate then
  /// runs up to 10 dimensions. (The Coxeter lattices, whose cells are not,
  /// use the faster weyl_chamber: A9^5 in 0.13 s against the perturbed
  /// certificate's 100 s.)
  double witness_perturbation = 0.0;
  /// The computation takes more than a few seconds (A13^7's cut to the Weyl
  /// chamber 20 s, A15^8's 5 minutes): the
  /// regeneration test (tests/lattice/catalog_test.cc) does not rerun it but
  /// checks the stored radius both ways (the stored deep hole at exactly that
  /// distance, an adversarial search never beyond it), and
  /// `spherecover generate-lattices --only NAME` reruns it.
  bool long_certificate = false;
};
/// Every lattice the catalog stores, in a fixed order.
const std::vector<CatalogEntry>& CatalogDefinition();

/// How BuildCatalogLattice and CheckLattice establish a covering radius.
struct CertifyOptions {
  /// The exact computation (Voronoi cell or Delaunay certificate) is run up
  /// to this dimension. Must be >= 0 (0: never).
  int voronoi_max_dim = 8;
  /// How CheckLattice computes the radius exactly (ComputeCoveringRadiusExactly).
  ExactRadiusMethod exact = ExactRadiusMethod::kAuto;
  /// The adversarial search that checks literature values and finds lower
  /// bounds; fixed seed so that generated files are reproducible. 256 starts
  /// keep regenerating the whole catalog within a few minutes on two cores;
  /// `lattice-check --starts` runs longer searches on demand.
  AdversarialOptions adversarial = {/*random_starts=*/256, /*ascent_iterations=*/200, /*seed=*/1};
  /// False, with *why (if not null) naming the field, its value and the
  /// rule, if a field is out of range.
  bool IsValid(std::string* why) const;
};

/// Builds an entry and establishes its minimal norm and covering radius.
/// Throws std::runtime_error if a literature value fails its checks (the
/// stored deep hole is not at that distance from the lattice, or the
/// adversarial search exceeds it).
Lattice BuildCatalogLattice(const CatalogEntry& entry, const CertifyOptions& options = {});

/// What `spherecover lattice-check` reports.
struct LatticeCheckReport {
  std::string name;                   ///< the lattice's name
  int dim = 0;                        ///< its dimension
  double covering_radius = 0.0;       ///< at the lattice's scale
  std::string method;                 ///< "voronoi", "delaunay", "literature", "lower_bound", ...
  double deep_hole_distance = 0.0;    ///< decoder distance of the stored deep hole
  double adversarial_max = 0.0;       ///< largest distance the search found
  std::int64_t samples = 0;           ///< decoder calls of the adversarial search
  std::int64_t voronoi_vertices = 0;  ///< Voronoi cell vertices (0 if not computed)
  std::int64_t relevant_vectors = 0;  ///< Voronoi-relevant vectors (0 if not computed)
  std::int64_t delaunay_simplices =
      0;                    ///< simplex classes of the Delaunay certificate (0 if not used)
  bool consistent = false;  ///< every check passed
  std::string message;      ///< "consistent", or which check failed and by how much
};
/// Recomputes and certifies a lattice's covering radius: exactly (Voronoi cell
/// or Delaunay certificate, as options.exact says) when dim <=
/// voronoi_max_dim; otherwise checks the stored value both ways.
LatticeCheckReport CheckLattice(const Lattice& lattice, const CertifyOptions& options = {});

/// The stored lattices (data/lattices), validated on load.
///
/// Immutable after Load; Default() is a process-wide instance loaded on
/// first use. All const methods may be called concurrently.
class Catalog {
 public:
  /// Loads and validates every *.json file of a directory (lattice_io.h).
  /// Throws DataFileError if it is not a directory, holds no lattice file,
  /// or a file fails validation.
  static Catalog Load(const std::string& directory);
  /// DataDirectory()/lattices, loaded once (thread-safe) and cached.
  static const Catalog& Default();

  /// Every stored lattice, in file-name order.
  const std::vector<Lattice>& lattices() const { return lattices_; }
  /// By name or alias (case-sensitive); "best" is not accepted here. Throws
  /// InvalidArgumentError listing close names when not found.
  const Lattice& Get(const std::string& name) const;
  /// As Get, but returns nullptr instead of throwing; the pointer stays
  /// valid as long as the catalog.
  const Lattice* Find(const std::string& name) const;
  /// The lattice of dimension n with the smallest certified thickness
  /// (computed or literature covering radius; never a lower-bound entry, nor
  /// one whose CatalogEntry::best_covering_candidate is false).
  /// Throws InvalidArgumentError for n outside 1..24 or with no entry.
  const Lattice& BestCovering(int n) const;
  /// Name or "best" with a dimension: "best" is BestCovering(dim); a name is
  /// Get(name), and throws InvalidArgumentError if dim > 0 and the
  /// lattice's dimension differs (dim <= 0 accepts any).
  const Lattice& Resolve(const std::string& name, int dim) const;

 private:
  std::vector<Lattice> lattices_;
};

/// Catalog::Default().BestCovering(n).
const Lattice& best_covering(int n);

/// The lattices of `catalog` with dimension `dim` whose covering radius is
/// certified (kComputed, kLiterature or kUpperBound: the ones
/// MakeLatticeCover of spherecover/cover/lattice_cover.h accepts), in
/// catalog order; empty if there are none.
std::vector<const Lattice*> CertifiedLattices(const Catalog& catalog, int dim);

/// The tie-break between two lattices whose covers are equally good
/// (RankLatticesByCount, the covering table's n_fewest and the study's
/// budget search): `best` (best_covering(n)) first, then the smaller
/// thickness, then the name. True if `a` goes before `b`.
bool PreferOnTie(const Lattice& a, const Lattice& b, const Lattice& best);

}  // namespace spherecover

#endif  // SPHERECOVER_LATTICE_CATALOG_H_
