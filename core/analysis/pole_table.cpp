#include "analysis/pole_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace maxq {

std::vector<PoleRow> poleTable(const Eigen::VectorXcd& poles) {
  std::vector<PoleRow> rows;
  rows.reserve(static_cast<size_t>(poles.size()));
  for (int i = 0; i < poles.size(); ++i) {
    PoleRow r;
    r.pole = poles[i];
    r.wn = std::abs(r.pole);
    r.zeta = r.wn > 0 ? -r.pole.real() / r.wn : std::numeric_limits<double>::quiet_NaN();
    rows.push_back(r);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const PoleRow& a, const PoleRow& b) {
    if (a.wn != b.wn) return a.wn < b.wn;
    return a.pole.imag() > b.pole.imag();
  });
  return rows;
}

}  // namespace maxq
