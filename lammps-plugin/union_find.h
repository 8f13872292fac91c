// jkrflow: disjoint sets over local indices (path halving, union by size), reused between calls
// so a compute that runs every N steps allocates nothing once the atom count settles.
#pragma once

#include <numeric>
#include <vector>

namespace jkrflow {

class UnionFind {
 public:
  void reset(int n)
  {
    parent.resize(n);
    size.assign(n, 1);
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int i)
  {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  }
  void unite(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }

 private:
  std::vector<int> parent, size;
};

}  // namespace jkrflow
