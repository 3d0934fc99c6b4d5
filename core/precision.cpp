#include "core/precision.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace dg {

double InputPrecision::positionError() const {
  // Three coordinates, each rounded by at most `quantization`; never below double's own
  // rounding of the largest coordinate.
  const double q = std::max(quantization, std::ldexp(max_abs, -53));
  return std::sqrt(3.0) * q;
}

double float32Quantization(double max_abs) {
  if (!(max_abs > 0) || !std::isfinite(max_abs)) return 0;
  int e = 0;
  std::frexp(max_abs, &e);  // max_abs = m · 2^e, m in [0.5, 1)
  return std::ldexp(1.0, e - 25);  // half the float32 spacing 2^(e−24) of [2^(e−1), 2^e)
}

void DecimalDigits::add(const char* p, const char* end) {
  if (p < end && (*p == '+' || *p == '-')) ++p;
  int after_point = 0, significant = 0;
  bool point = false, any = false, leading = true;
  for (; p < end; ++p) {
    if (std::isdigit(static_cast<unsigned char>(*p))) {
      any = true;
      if (point) ++after_point;
      if (*p != '0') leading = false;
      if (!leading) ++significant;
    } else if (*p == '.' && !point) {
      point = true;
    } else {
      break;
    }
  }
  if (!any) return;
  long exponent = 0;
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool neg = false;
    if (p < end && (*p == '+' || *p == '-')) neg = *p++ == '-';
    for (; p < end && std::isdigit(static_cast<unsigned char>(*p)); ++p)
      if (exponent < 100000) exponent = exponent * 10 + (*p - '0');
    if (neg) exponent = -exponent;
  }
  if (significant == 0) return;  // a zero is exact however it is written
  ++nonzero_;
  ++decimals_[int(std::clamp<long>(after_point - exponent, -1000, 1000))];
  ++significant_[std::min(significant, 1000)];
}

namespace {
// The largest count that at least half of the `total` coordinates reach, and how many have it.
std::pair<int, long long> writtenCount(const std::map<int, long long>& hist, long long total) {
  long long reached = 0;
  for (auto it = hist.rbegin(); it != hist.rend(); ++it) {
    reached += it->second;
    if (2 * reached >= total) return {it->first, it->second};
  }
  return {0, 0};
}
}  // namespace

double DecimalDigits::quantization(double max_abs) const {
  if (nonzero_ == 0 || !(max_abs > 0)) return 0;
  const auto [s, s_share] = writtenCount(significant_, nonzero_);
  const auto [d, d_share] = writtenCount(decimals_, nonzero_);
  if (s < 4) return 0;  // short numbers: exact
  if (d_share > s_share) return 0.5 * std::pow(10.0, -d);  // a fixed count of decimals
  return 0.5 * std::pow(10.0, std::floor(std::log10(max_abs)) - s + 1);  // of significant digits
}

double maxAbsCoordinate(const std::vector<Vec3>& positions) {
  double m = 0;
  for (const Vec3& p : positions) m = std::max(m, p.cwiseAbs().maxCoeff());
  return m;
}

Tolerances effectiveTolerances(const Tolerances& requested, double diagonal, const InputPrecision& precision,
                               const PrecisionMultiples& k) {
  Tolerances t = requested;
  if (!(diagonal > 0)) return t;
  const double e = precision.positionError() / diagonal;  // relative to the diagonal
  t.weld = std::max(t.weld, k.weld * e);
  t.coplanar_offset = std::max(t.coplanar_offset, k.coplanar_offset * e);
  t.plane_clearance = std::max(t.plane_clearance, k.plane_clearance * e);
  t.on_plane = std::max(t.on_plane, k.on_plane * e);
  return t;
}

void checkResolvable(const InputPrecision& precision, double diagonal, const std::string& source) {
  const double e = precision.positionError();
  if (e > 1e-3 * diagonal) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "too coarse for the part's size: its %s coordinates reach %.3g, where they resolve only "
                  "%.3g, more than 1/1000 of the part's diagonal (%.3g); move the part nearer its file origin",
                  precision.encoding.c_str(), precision.max_abs, precision.quantization, diagonal);
    throw Error(source, buf);
  }
}

bool tolerancesRaised(const Tolerances& a, const Tolerances& b) {
  return a.weld != b.weld || a.coplanar_offset != b.coplanar_offset || a.plane_clearance != b.plane_clearance ||
         a.on_plane != b.on_plane;
}

std::string roundingHint(const Tolerances& requested, const Tolerances& effective, const InputPrecision& precision) {
  if (!tolerancesRaised(requested, effective)) return {};
  char buf[200];
  std::snprintf(buf, sizeof buf, " (its %s coordinates resolve only %.2g here: the file may be too coarse for the part's size)",
                precision.encoding.c_str(), precision.quantization);
  return buf;
}

std::string precisionNote(const Tolerances& requested, const Tolerances& effective, const InputPrecision& precision,
                          double diagonal, const Vec3& bbox_centre) {
  if (!(diagonal > 0) || !(precision.quantization > requested.coplanar_offset * diagonal)) return {};
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "the part sits %.3g diagonals from its file origin and its %s coordinates resolve %.2g of "
                "the diagonal there, so length tolerances were raised to %.2g of it (results are good to that)",
                bbox_centre.norm() / diagonal, precision.encoding.c_str(), precision.quantization / diagonal,
                effective.coplanar_offset);
  return buf;
}

}  // namespace dg
