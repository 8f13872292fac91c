// The normal laws a keyword can choose (pair_style jkr/rolling normal NAME; fix wall/jkr follows
// the pair style). A new law is one header with the interface of normal_law.h and one entry in
// the list below.
#pragma once

#include "normal_dmt.h"
#include "normal_hertz.h"
#include "normal_jkr.h"

#include <string>
#include <type_traits>

namespace jkrflow {
namespace contact {
namespace normal {

template <class... L> struct List {
  static constexpr int size = sizeof...(L);

  /// The index of the law called name; -1 if there is none.
  static int find(const std::string &name)
  {
    int i = 0, found = -1;
    ((found = found < 0 && name == L::name ? i : found, i++), ...);
    return found;
  }
  /// The index of the law with restart id; -1 if there is none.
  static int find_id(int id)
  {
    int i = 0, found = -1;
    ((found = found < 0 && id == L::id ? i : found, i++), ...);
    return found;
  }
  /// The names, for error messages: "a, b or c".
  static std::string names()
  {
    std::string s;
    int i = 0;
    ((s += (i == 0 ? "" : i == size - 1 ? " or " : ", ") + std::string(L::name), i++), ...);
    return s;
  }
  /// Calls f(L{}) with the law of index i (0 <= i < size).
  template <class F> static void visit(int i, F &&f)
  {
    int k = 0;
    ((k++ == i ? (f(L{}), 0) : 0), ...);
  }
  static constexpr bool ids_unique()
  {
    constexpr int ids[] = {L::id...};
    for (int a = 0; a < size; a++)
      for (int b = a + 1; b < size; b++)
        if (ids[a] == ids[b]) return false;
    return true;
  }
  static constexpr bool slots_fit() { return ((L::slots <= NORMAL_SLOTS) && ...); }
  static constexpr bool all_hertz_without_adhesion() { return (L::hertz_without_adhesion && ...); }
};

using Laws = List<JKR, Hertz, DMT>;

static_assert(Laws::ids_unique(), "each normal law needs its own restart id");
static_assert(Laws::slots_fit(), "a normal law uses more history slots than NORMAL_SLOTS");
// A history written by Hertz (gamma = 0 between runs) must read as "not formed" to JKR: Hertz's
// slot is JKR's warm start, and JKR's deltaC slot stays 0 under Hertz.
static_assert(Laws::all_hertz_without_adhesion(), "dispatch() runs Hertz for a scene without adhesion");
static_assert(Hertz::A_PREV == JKR::S && Hertz::A_PREV != JKR::DELTAC,
              "Hertz's radius slot must be JKR's warm start, not its deltaC");

/// Runs f(Law{}, std::bool_constant<DAMPED>{}) for a host's contact loop: the law of index i of
/// LAWS, or Hertz where no pair of types has adhesion (every law is Hertz at gamma = 0, asserted
/// above), with damping compiled in only where a pair has it. The feature set is fixed per run at
/// init, so a scene pays only for what it uses.
template <class LAWS, class F> void dispatch(int i, bool any_adhesive, bool any_damped, F &&f)
{
  auto with_damping = [&](auto law) {
    if (any_damped) f(law, std::true_type{});
    else f(law, std::false_type{});
  };
  if (any_adhesive) LAWS::visit(i, with_damping);
  else with_damping(Hertz{});
}

}  // namespace normal
}  // namespace contact
}  // namespace jkrflow
