// What compute agglomerate reads from the contact styles, without knowing their classes: the live
// contacts of a pair style (Pair::extract("jkrflow_contacts")) and the wall contacts of a fix
// (Fix::extract("jkrflow_wall_touches")). Another contact style offers them by implementing these
// interfaces and answering the extract call.
#pragma once

#include <functional>

namespace jkrflow {

/// The live contacts of a pair style.
class ContactGraph {
 public:
  /// Whether a force computation has run, so that the contacts are known.
  virtual bool has_contacts() const = 0;
  /// Calls f(i, j) for every live contact: i owned, j owned or ghost; with newton_pair off a pair
  /// with a ghost appears on both ranks.
  virtual void for_each_contact(const std::function<void(int, int)> &f) const = 0;

 protected:
  ~ContactGraph() = default;   // not deleted through the interface (no virtual destructor to clash
                               // with the host class's, whose exception specification varies)
};

/// The particles in contact with the walls of a fix.
class WallTouches {
 public:
  /// Whether local atom i is in contact with any wall of the fix.
  virtual bool touching(int i) const = 0;

 protected:
  ~WallTouches() = default;
};

}  // namespace jkrflow
