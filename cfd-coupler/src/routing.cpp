#include "jkrflow/coupler/routing.h"

#include <algorithm>
#include <cmath>

namespace jkrflow {
namespace coupler {

Router::Router(std::vector<Box> cfd_boxes, Periodicity periodicity, double margin) :
    boxes(std::move(cfd_boxes)), per(periodicity), margin_(margin)
{
  // Shifts by -L, 0, +L in every periodic direction; the unshifted one first.
  shifts.push_back({0.0, 0.0, 0.0});
  for (int a = -1; a <= 1; a++)
    for (int b = -1; b <= 1; b++)
      for (int c = -1; c <= 1; c++) {
        const int k[3] = {a, b, c};
        bool ok = !(a == 0 && b == 0 && c == 0);
        std::array<double, 3> s{};
        for (int d = 0; d < 3 && ok; d++) {
          if (k[d] != 0 && !per.periodic[d]) ok = false;
          s[d] = k[d] * per.length[d];
        }
        if (ok) shifts.push_back(s);
      }
}

void Router::destinations(const double *x, std::vector<Destination> &out) const
{
  out.clear();
  for (int r = 0; r < int(boxes.size()); r++) {
    for (const auto &s : shifts) {
      const double y[3] = {x[0] + s[0], x[1] + s[1], x[2] + s[2]};
      if (boxes[r].contains(y, margin_)) {
        out.push_back({r, s});
        break;   // the first image found (the unshifted one when it fits) serves this rank
      }
    }
  }
}

void SendPlan::build(const Router &router, const double *x, int n, int stride)
{
  const int nr = router.ncfd();
  counts.assign(nr, 0);
  displs.assign(nr, 0);
  outside.clear();
  std::vector<std::vector<std::pair<int, std::array<double, 3>>>> per_rank(nr);
  std::vector<Destination> dest;
  for (int i = 0; i < n; i++) {
    router.destinations(x + std::size_t(i) * stride, dest);
    if (dest.empty()) outside.push_back(i);
    for (const auto &d : dest) per_rank[d.rank].push_back({i, d.shift});
  }
  index.clear();
  shift.clear();
  for (int r = 0; r < nr; r++) {
    counts[r] = int(per_rank[r].size());
    displs[r] = int(index.size());
    for (const auto &p : per_rank[r]) {
      index.push_back(p.first);
      shift.push_back(p.second);
    }
  }
}

}  // namespace coupler
}  // namespace jkrflow
