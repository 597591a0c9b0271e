// Copyright 2026 The spherecover Authors.
/// \file
/// Covering tables (docs/covers.md, "Tables"): for a dimension n
/// and a ratio R/eps, how many balls of radius eps cover a ball of radius R.
///
/// One row holds
///  - n_centered: the lattice cover of best_covering(n) with a lattice point
///    at the centre (paper Fig. 2), counted by CountLatticeCover;
///  - n_optimized: the same lattice with the offset search of
///    LatticeCoverOptions::Placement::kOptimized;
///  - n_fewest: the fewest centres of a centred cover by ANY certified
///    catalog lattice of dimension n (RankLatticesByCount's candidates,
///    lattice_cover.h), with that lattice's name: best_covering(n), the
///    thinnest lattice, is not the one with the smallest cover at every
///    ratio (8-D: A8* has 1087 centres at R/eps = 1.25, SC8 2389), and a
///    controller wants the smallest N;
///  - n_refined: FewerBalls (refine.h), where feasible: n <= 4, where the
///    refined cover is certified exactly (in 4-D from the shell cover when
///    it has fewer centres: refined_shell_start), and a small count (when
///    the optimised count already equals lower_bound it is optimal and is
///    taken as the refined count, as always in 1-D);
///  - n_shell: the shell cover (shell_cover.h) with the fewest centres, and
///    n_best: the fewest of the row's certified counts (CoveringTableRow);
///  - volume_bound = (R/eps)^n and lower_bound = ceil(volume_bound), raised
///    to n + 1 when R/eps > 1: a RIGOROUS lower bound on the number of balls
///    of ANY cover, since N balls of radius eps cover a ball of radius R only
///    if N V_n eps^n >= V_n R^n, and n balls never cover when R > eps (their
///    centres lie in a hyperplane, and a point of the ball on its normal is
///    at least R from it; docs/theory.md, section 3);
///  - cfr_bound = tau_n (R/eps)^n: the paper's bound (9), N >= tau_2
///    (R/eps)^2, generalised to n dimensions with the Coxeter-Few-Rogers
///    thickness tau_n. It is the density bound for coverings of the whole
///    space applied to one ball, as the paper does: a HEURISTIC for large
///    R/eps, NOT a lower bound for a finite ratio (at R/eps = 1 one ball
///    suffices, while tau_n > 1 for n >= 2). It is never called lower_bound.
///
/// The Coxeter-Few-Rogers bound (H. S. M. Coxeter, L. Few, C. A. Rogers,
/// "Covering space with equal spheres", Mathematika 6 (1959) 147-157; Conway
/// & Sloane, SPLAG, ch. 2 sec. 1.3): every covering of R^n by equal balls has
/// thickness >= tau_n, where tau_n is the ratio of the sum of the volumes of
/// the intersections of a regular n-simplex with the n + 1 balls centred at
/// its vertices whose radius is the simplex's circumradius, to the volume of
/// the simplex. tau_n ~ n / (e sqrt(e)) (SPLAG ch. 2 sec. 1.3).
///
/// How tau_n is computed here. The circumradius R_c of the regular simplex
/// with unit edges is sqrt(n / (2(n + 1))) and its height R_c (1 + 1/n)
/// exceeds R_c, so each ball meets the simplex exactly in the cone of the
/// simplex at that vertex: the intersection has volume omega_n V_n R_c^n,
/// where omega_n is the vertex's solid angle as a fraction of the whole
/// sphere. Hence
///   tau_n = (n + 1) omega_n V_n R_c^n / vol(simplex),
///   vol(simplex) = sqrt(n + 1) / (n! 2^(n/2)).
/// omega_n is the normalised volume of the regular spherical (n-1)-simplex
/// with dihedral angles arccos(1/n) (the vertex figure), computed from
/// Schlaefli's differential formula for spherical simplices, d vol_k =
/// 1/(k-1) sum over the codimension-2 faces F of vol_{k-2}(F) d(angle at F).
/// For the regular spherical k-simplex S_k(a) of dihedral angle a, all
/// k (k+1)/2 such faces are regular (k-2)-simplices of dihedral angle b with
/// sec b = sec a - 2 (project the facet normals, of mutual inner product
/// -cos a, off two of them), so
///   dS_k/da = (k (k + 1) / 2) / (k - 1) * S_{k-2}(b(a)),
/// with S_k = 0 at the degenerate angle a = arccos(1/k) (the normals become
/// dependent and the simplex flat), S_1(a) = a and S_2(a) = 3a - pi (Girard).
/// This is the recursion behind Rogers' and Schlaefli's function in SPLAG
/// ch. 1. Each level is integrated by Gauss-Legendre quadrature in
/// t (a = a0 + (a - a0) t^2, which removes the half-integer power at the
/// degenerate end) and the lower level is interpolated in Chebyshev
/// polynomials of sqrt(a - a0). Integrating from the degenerate end keeps
/// every term positive, so there is no cancellation: the result is good to
/// about 1e-12 relatively for every n <= 32, the range accepted. The same omega_n gives Rogers'
/// packing bound sigma_n = (n + 1) omega_n V_n 2^-n / vol(simplex), which
/// SPLAG tabulates (Table 1.2), and tau_n = (2n / (n + 1))^(n/2) sigma_n
/// (the balls' radii differ by that factor: circumradius against half an
/// edge; SPLAG ch. 2 sec. 1.3); the tests check both against published
/// values.
///
/// Counting costs (see CoveringTableOptions::work_budget): a clip enumerates
/// about Theta (R/eps + 1)^n candidates (Theta the lattice thickness), each
/// tested against the cell's facets, and the offset search repeats the clip
/// some 40 n times per start. Beyond the budget a centred count is the
/// sampled estimate of CountLatticeCover (exact = false; the method gives
/// its standard error, 0.3-4 % with the default estimate_paths) and a
/// refined count is not computed (kNotComputed, with the reason). Where the
/// centred count is exact but two whole offset searches do not fit, the
/// search is capped at the clips the budget allows
/// (LatticeCoverOptions::max_clips: the starts first, then pattern searches
/// from the best), provided that is at least 3 (the centred and deep-hole
/// offsets and the final count); below that, or when the centred count is an
/// estimate, the optimised count is not computed either. Above 12 dimensions the clip is
/// conservative (lattice_cover.h): exact counts there are those of valid but larger covers, and say
/// so, and the estimates are of the same conservative clip.
///
/// Determinism: a row depends only on (dim, ratio, options) -- never on
/// timing or threads -- except the `seconds` fields.
/// Thread safety: ComputeCoveringTableRow is reentrant; rows may be computed
/// concurrently from many threads.
#ifndef SPHERECOVER_COVER_TABLE_H_
#define SPHERECOVER_COVER_TABLE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spherecover/cover/refine.h"

namespace spherecover {

/// The format tag ("format" field) of the table files this version reads
/// and writes (data/tables).
inline constexpr const char* kTableFormat = "spherecover-table/1";

/// omega_n: the solid angle at a vertex of the regular n-simplex as a
/// fraction of the whole sphere (1/2 for n = 1, 1/6 for n = 2, arccos(23/27)
/// / (4 pi) for n = 3). Throws InvalidArgumentError unless 1 <= n <= 32.
double RegularSimplexVertexAngle(int n);
/// Rogers' simplex bound sigma_n on the density of a packing of equal balls
/// (C. A. Rogers, Proc. London Math. Soc. 8 (1958) 609-620; SPLAG ch. 1 and
/// its Table 1.2, which lists the centre density sigma_n / V_n).
/// Same range as above.
double RogersPackingBound(int n);
/// The Coxeter-Few-Rogers bound tau_n on the thickness of any covering of R^n
/// by equal balls (tau_1 = 1, tau_2 = 2 pi / (3 sqrt 3)). Same range.
double CoxeterFewRogersThickness(int n);

/// Budgets and seeds of ComputeCoveringTableRow; stored with every row so a
/// table can be reproduced (SameTableOptions).
struct CoveringTableOptions {
  /// Work allowed for EACH count of a row, in units of one facet test: a
  /// clip of C candidates against a cell of P facet pairs costs
  /// C (P + 100) (the 100 is the enumeration and the quick accept of a
  /// candidate, measured against the facet tests). One unit takes about
  /// 0.05-0.3 microseconds on the project's machine, so the default allows a
  /// few minutes per count at most. With it the full table (n = 1..24, six
  /// ratios) took 17.9 min of CPU time, and the capped offset searches of
  /// n = 6..14 then 31.6 min more (commit 296c7f6, data/tables/README.md).
  /// Must be > 0.
  double work_budget = 1e9;
  /// Hard cap on the candidates of one clip (memory: every candidate of a
  /// centred count is visited once, but none is stored). Must be >= 1.
  std::int64_t max_points = 2'000'000;
  /// Random starts of the offset search (LatticeCoverOptions). Fewer are
  /// used when the budget allows only fewer: (starts + 2) 40 n C (P + 100)
  /// must fit work_budget; below zero starts the search is capped instead
  /// (the file comment). Must be >= 0.
  int optimization_starts = 24;
  /// Seed of the offset search and the refinement.
  std::uint64_t seed = 1;
  /// Refined counts are computed for n <= refine_max_dim, where FewerBalls'
  /// covers are certified exactly (kExact: CGAL in 2-D and 3-D, the exact
  /// n-D check of certificate.h in 4-D; n = 1 exactly too). In 4-D the
  /// refinement starts from the shell cover when it has fewer centres than
  /// the optimised lattice cover (a shell of n + 1 centres is already the
  /// fewest possible). Above 4-D it is not run. Must be in 0..4.
  int refine_max_dim = 4;
  /// ... and only when the cover it starts from (the optimised lattice
  /// cover, or the 4-D shell cover) has at most this many
  /// centres: FewerBalls re-optimises all centres for every centre it tries
  /// to remove, so its cost grows steeply (2-D from 28 centres: 16 s; 3-D
  /// from 27 centres: 5 min, one core). Must be >= 1.
  int refine_max_count = 30;
  /// RefineOptions::starts of the refinement. Must be >= 1.
  int refine_starts = 120;
  /// RefineOptions::hops of the refinement (2-D and 3-D rows; they stop
  /// once the cover holds). Must be >= 0. A table file written before this
  /// option existed has none, and reads as 0, which is what it ran.
  int refine_hops = 200;
  /// Whether n_fewest is computed: one centred count (the budget above, per
  /// lattice) for every certified catalog lattice of the dimension (3 to 9
  /// of them). A table file written before this option existed has none,
  /// and reads as false, which is what it ran.
  bool rank_lattices = true;
  /// LatticeCoverOptions::estimate_paths of every count beyond the budget:
  /// the random descents of the sampled estimate (standard error 0.3-4 %
  /// with 4000), or 0 for the volume formula. A table file written before
  /// this option existed has none, and reads as 0, which is what it ran.
  /// Must be >= 0.
  std::int64_t estimate_paths = 4000;
  /// False, with *why naming the field, value and rule, if a field is out of
  /// range.
  bool IsValid(std::string* why) const;
};

/// One count of a row.
struct TableCount {
  /// Whether the value is exact, an estimate, or missing.
  enum class Kind {
    kExact,        ///< the exact number of centres of the cover described
    kEstimate,     ///< an estimate (the method says which)
    kNotComputed,  ///< beyond the budget or not applicable (the method says why)
  };
  Kind kind = Kind::kNotComputed;  ///< exact, estimate or not computed
  std::int64_t value = 0;          ///< 0 when kNotComputed
  std::string method;              ///< how the count was obtained, or why it is missing
  double seconds = 0.0;            ///< wall-clock time spent on this count
  /// True unless kind is kNotComputed.
  bool computed() const { return kind != Kind::kNotComputed; }
};
/// "exact", "estimate" or "not_computed"; "?" for an invalid value.
const char* ToString(TableCount::Kind kind);

/// One row of the covering table: the centre counts of one (n, R/eps).
struct CoveringTableRow {
  int dim = 0;                     ///< n, 1..24
  double ratio = 0.0;              ///< R / eps
  std::string lattice;             ///< best_covering(dim).name()
  double lattice_thickness = 0.0;  ///< that lattice's thickness Theta
  /// Centres of the centred lattice cover (MakeLatticeCover kCentered), of
  /// the optimised one (kOptimized) and of FewerBalls (n <= refine_max_dim).
  ///@{
  TableCount centered, optimized, refined;
  ///@}
  /// Why `refined` has the value it has, as data (refined.method says it in
  /// prose, for people): a caller tells a count beyond the time limit from
  /// one beyond refine_max_count without reading the text.
  enum class RefinedReason {
    kRefined,        ///< FewerBalls ran and its cover is certified: its count
    kAlreadyFewest,  ///< the start already has the fewest balls possible
                     ///< (lower_bound, or a shell of n + 1): its count, no
                     ///< refinement run
    kAboveMaxDim,    ///< not computed: n > options.refine_max_dim
    kAboveMaxCount,  ///< not computed: the start has more than
                     ///< options.refine_max_count centres
    kNoExactStart,   ///< not computed: the optimised count is not exact
    kOverTimeLimit,  ///< not computed: FewerBalls' estimate exceeds
                     ///< RefineOptions::max_seconds (refined_over_budget)
    kNotCertified,   ///< not computed: the refined cover's certificate is
                     ///< not exact (or kLattice) within eps
    kNotRecorded,    ///< the row was read from a table file (below)
  };
  /// Set by ComputeCoveringTableRow. Not written to table files, whose
  /// n_refined_method already records the reason for a reader and whose
  /// format (spherecover-table/1) stays as it is: a row read from a file
  /// has kNotRecorded.
  RefinedReason refined_reason = RefinedReason::kNotRecorded;
  /// With kOverTimeLimit, FewerBalls' refusal (TryFewerBalls, refine.h):
  /// the stage, its estimate (> max_seconds), the limit, and the centres of
  /// the cover it would start from. Empty otherwise, and not written to
  /// files either.
  std::optional<FewerBallsOverBudget> refined_over_budget;
  /// The fewest centres of a centred cover over every certified catalog
  /// lattice of dimension n, each counted like `centered` (same budget
  /// rule). The smallest EXACT count wins; only when no count is exact the
  /// smallest estimate (an exact count is that of a cover one can build
  /// within the budget; an estimate, however close, is not). Ties go to best_covering(n),
  /// then the smaller thickness, then the name. Its method lists every
  /// candidate's count. Not computed when options.rank_lattices is false.
  TableCount fewest;
  std::string fewest_lattice;  ///< the lattice of `fewest`; "" if not computed
  /// The shell cover with the fewest centres that covers R/eps
  /// (PlanShellCover, shell_cover.h): exact and certified by construction,
  /// or not computed where no certified code reaches the ratio.
  TableCount shell;
  std::string shell_code;  ///< its code, "+centre" with a central ball; "" if none
  /// The shell code `refined` started from (in 4-D, the shell cover when it
  /// has fewer centres than the optimised lattice cover); "" when it
  /// started from the optimised lattice cover of `lattice` or is not
  /// computed. Derived from the other fields, like `shell` and `best`.
  std::string refined_shell_start;
  /// The fewest centres of a certified cover over every count of the row:
  /// the smallest exact count of centered, optimized, fewest, refined (n <=
  /// 3, where its certificate is exact) and shell; when none is exact the
  /// smallest estimate. On a tie the first of centered, optimized, fewest,
  /// shell, refined. shell and best depend only on the other fields, so
  /// they are recomputed when a row is read (a file written before them
  /// gains them).
  TableCount best;
  /// Where `best` comes from: "lattice:A8*:centered", "lattice:A2*:optimized",
  /// "refined" or "shell:E8-roots"; "" if nothing is computed.
  std::string best_method;
  double volume_bound = 0.0;  ///< (R/eps)^n, rigorous
  /// max(ceil(volume_bound), n + 1 when R/eps > 1), rigorous (saturates)
  std::int64_t lower_bound = 0;
  double cfr_thickness = 0.0;    ///< tau_n
  double cfr_bound = 0.0;        ///< tau_n (R/eps)^n: heuristic, see above
  CoveringTableOptions options;  ///< what the row was computed with
  double seconds = 0.0;          ///< wall-clock time of the whole row
  /// "n = 2, R/eps = 2.35 (A2*): centered 13, optimized 12, refined 9;
  ///  lower bound 6, CFR 6.68 (2.1 s)", estimates marked with '~'.
  std::string BriefReport() const;
};

/// "refined", "already_fewest", "above_refine_max_dim",
/// "above_refine_max_count", "no_exact_start", "over_time_limit",
/// "not_certified" or "not_recorded"; "?" for an invalid value.
const char* ToString(CoveringTableRow::RefinedReason reason);

/// Computes one row: the ball B(0, ratio) covered at eps = 1 (counts depend
/// on R/eps only). Throws InvalidArgumentError if dim is outside 1..24 (the
/// catalog), ratio is not finite, > 0 and <= 1e6, or the options are invalid.
CoveringTableRow ComputeCoveringTableRow(int dim, double ratio,
                                         const CoveringTableOptions& options = {});

/// Where a table file came from.
struct TableProvenance {
  std::string command;  ///< the command line that wrote the file
  std::string version;  ///< spherecover version; Version() when empty
};

/// A table file, format "spherecover-table/1":
///   {"format": "spherecover-table/1",
///    "provenance": {"command": "...", "version": "0.1.0"},
///    "rows": [{"dim": 2, "ratio": 2.35, "lattice": "A2*",
///              "lattice_thickness": 1.2092,
///              "n_centered": 13, "n_centered_exact": true,
///              "n_centered_method": "enumeration: ...",
///              "n_optimized": ..., "n_refined": null,
///              "fewest_lattice": "A2*", "n_fewest": 13, ...,
///              "n_refined_exact": null, "n_refined_method": "why not",
///              "lower_bound": 6, "volume_bound": 5.5225,
///              "cfr_thickness": 1.2092, "cfr_bound": 6.678,
///              "options": {...}, "seconds": 2.1, ...}, ...]}
/// A count is null (with its _exact null too) when not computed; its _method
/// then says why. Rows are written sorted by (dim, ratio); numbers with
/// round-trip precision. Deterministic apart from the seconds fields.
///@{
std::string CoveringTableRowJson(const CoveringTableRow& row);  ///< one object
std::string CoveringTableToJson(const std::vector<CoveringTableRow>& rows,
                                const TableProvenance& provenance);
///@}
/// The options as the JSON object every row stores under "options" (work
/// budget, point cap, starts, seed, refinement limits); other files that
/// record the table options they were computed with (the study) use it too.
std::string CoveringTableOptionsJson(const CoveringTableOptions& options);
/// The rows only, as a JSON array (what `spherecover table --json` prints).
std::string CoveringTableRowsJson(const std::vector<CoveringTableRow>& rows);

/// Parses and validates a table file (`file` names it in messages). Throws
/// DataFileError(file, field, reason) for invalid JSON, a wrong format, a
/// missing or mistyped field, a dimension outside 1..24, a ratio outside
/// (0, 1e6], invalid options, a count kind inconsistent with its value,
/// or two rows with the same (dim, ratio).
std::vector<CoveringTableRow> CoveringTableFromJson(const std::string& text,
                                                    const std::string& file,
                                                    TableProvenance* provenance = nullptr);
/// Reads the file at path and parses it as CoveringTableFromJson does;
/// DataFileError (field "") when the file cannot be opened.
std::vector<CoveringTableRow> ReadCoveringTableFile(const std::string& path,
                                                    TableProvenance* provenance = nullptr);

/// True when the rows were computed with the same options (the seconds and
/// methods aside, a row then reproduces exactly); otherwise *why names the
/// first field that differs and both values. With dim in 1..24, only the
/// options that can change a row of that dimension are compared: the
/// refinement's hops run in 2-D and 3-D only (FewerBalls, refine.h), so
/// refine_hops is ignored for other dims, refine_max_dim matters only for a
/// dim that one of the two values refines and the other does not, and the
/// refinement's settings (refine_max_count, refine_starts, refine_hops) only
/// for a dim that both refine (dim = 0, the default, compares every field).
bool SameTableOptions(const CoveringTableOptions& a, const CoveringTableOptions& b,
                      std::string* why, int dim = 0);

}  // namespace spherecover

#endif  // SPHERECOVER_COVER_TABLE_H_
