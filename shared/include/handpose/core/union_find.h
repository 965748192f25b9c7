// A union-find over indices 0..n-1 in a plain vector (`parent[i] == i` for a
// root), for the connected pieces of a mask's runs and the clusters of a point
// cloud. A set's root is always its lowest index, so the sets come out in the
// order of their first element.
#pragma once

#include <vector>

namespace handpose {

inline int UnionFindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];  // path halving
  return i;
}

inline void UnionFindJoin(std::vector<int>& parent, int a, int b) {
  a = UnionFindRoot(parent, a);
  b = UnionFindRoot(parent, b);
  if (a < b) {
    parent[b] = a;
  } else {
    parent[a] = b;
  }
}

}  // namespace handpose
