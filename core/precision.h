#pragma once
// How finely an input resolves its coordinates, and the length tolerances that this forces
// (DESIGN.md, Tolerances): a tolerance relative to the part's diagonal is never allowed to fall
// below what the file's own rounding can honour. A part exported in assembly coordinates (a
// 40 mm bracket 2 m from the origin) in float32 carries about 2^-24 × 2000 mm ≈ 1.2e-4 mm of
// rounding in every coordinate; the default coplanar offset (1e-6 × 70 mm) is far below that.
#include <map>
#include <string>
#include <vector>

#include "core/dual_space.h"
#include "core/tolerances.h"

namespace dg {

// The resolution of one file's coordinates. `quantization` bounds the rounding of any single
// coordinate (file units): half a unit in the last place of float32 at the largest |coordinate|,
// or, for text, half a unit of the last decimal digit written (the largest over all coordinates),
// never below double precision's own rounding.
struct InputPrecision {
  std::string encoding = "double";  // "float32" (binary STL, assimp), "decimal" (text), "double"
  double quantization = 0;          // file units; 0 = exact (positions made in code)
  double max_abs = 0;               // the largest |coordinate| of the file, file units
  // Bound on the error of one position (all three coordinates rounded), file units.
  double positionError() const;
};

// float32 storage of coordinates whose largest magnitude is `max_abs`: 2^-24 · 2^⌈log2 max_abs⌉,
// half the spacing of float32 values there (2^-24·|x| rounded up to a power of two).
double float32Quantization(double max_abs);

// The digits of one text file's coordinates, gathered token by token, and the rounding they
// reveal. Writers round either to a fixed count of decimals (printf's %f: "0.500000") or of
// significant digits (%g, %.17g): then most coordinates use that full count. The count a file
// was written with is the largest one that at least half of its non-zero coordinates reach
// (one odd longer number does not move it); the writer is whichever of the two counts more
// coordinates share exactly. Numbers that mostly carry fewer than 4 significant digits are
// taken as exact (hand-made "20 15 -5" or "0.025"): their values are the geometry.
class DecimalDigits {
public:
  // One coordinate as written (sign, digits, optional point and exponent).
  void add(const char* begin, const char* end);
  // Half a unit in the writer's last place at the file's largest magnitude (file units), or 0
  // when the numbers look exact.
  double quantization(double max_abs) const;

private:
  long long nonzero_ = 0;
  std::map<int, long long> decimals_, significant_;  // count of coordinates by digits
};

// The largest |coordinate| of the positions (0 for none).
double maxAbsCoordinate(const std::vector<Vec3>& positions);

// The multiples of the position error that each length tolerance keeps at least (why these: a
// point carries up to e of rounding, a fitted plane another e over the face, so a point on the
// face lies within about 2e of the fitted plane; 8e leaves a margin of 4 on that).
struct PrecisionMultiples {
  double weld = 2;             // two roundings of one point differ by up to 2e
  double coplanar_offset = 8;
  double plane_clearance = 4;  // a plane's offset is uncertain by about 2e: signs stay right
  double on_plane = 8;
  double features = 100;       // structure is trusted where features exceed this × quantization
  double decisions = 4;        // ... and every merge decision clears its threshold by this × e
};

// The tolerances in force for one part: each length tolerance of `requested` (× diagonal) raised,
// where the input's precision would undercut it, to its multiple of the position error, and given
// back relative to the diagonal again (so everything downstream reads one struct). Angles are
// unchanged: an angle between fitted planes does not grow with the distance from the origin.
Tolerances effectiveTolerances(const Tolerances& requested, double diagonal, const InputPrecision& precision,
                               const PrecisionMultiples& multiples = {});

// Refuses (dg::Error naming `source`) a part that its coordinates cannot resolve at all: a
// position error above 1e-3 of the diagonal leaves no tolerance meaningful (a unit cube written
// at 1e15, where doubles are 0.125 apart).
void checkResolvable(const InputPrecision& precision, double diagonal, const std::string& source);

// True when at least one length tolerance had to be raised.
bool tolerancesRaised(const Tolerances& requested, const Tolerances& effective);

// The clause that ends every error the input's rounding can cause (a rest face off the hull, a
// self-intersection, an origin too near a face plane): " (its float32 coordinates resolve only
// 6.1e-05 here: the file may be too coarse for the part's size)" when the input's precision
// raised a length tolerance above `requested` (so the rounding, not the part, may be at fault),
// else empty. `precision.quantization` is in file units.
std::string roundingHint(const Tolerances& requested, const Tolerances& effective, const InputPrecision& precision);

// One line for a user when the input's quantization exceeds the requested coplanar offset
// (empty otherwise): how far the part sits from its file origin in diagonals and the precision
// results have, e.g.
// "the part sits 1000 diagonals from its file origin; float32 coordinates resolve 6.1e-05 of the
// diagonal there, so tolerances were raised to 4.9e-04 of it (positions are good to that)".
// `bbox_centre` is the part's bounding-box centre in the file frame.
std::string precisionNote(const Tolerances& requested, const Tolerances& effective, const InputPrecision& precision,
                          double diagonal, const Vec3& bbox_centre);

}  // namespace dg
