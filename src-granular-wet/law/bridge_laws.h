// GRANULAR-WET: the capillary laws a scene can name (pair_style ... law NAME), and the one map
// from a law to its policy class (capillary.h). Adding a law: its policy there, its number
// here, one case in with_bridge_law.
#pragma once

#include "capillary.h"

#include <string>
#include <string_view>

namespace granular_wet {

// (the numbers are written in restart files)
enum class BridgeLaw : int { Paper = 0, Radius = 1, Willett = 2 };
constexpr BridgeLaw bridge_laws[] = {BridgeLaw::Paper, BridgeLaw::Radius, BridgeLaw::Willett};
constexpr BridgeLaw default_bridge_law = BridgeLaw::Radius;

// fn(Policy{}) for the policy of `law`, and its result: the kernel's template argument.
template <class Fn> decltype(auto) with_bridge_law(BridgeLaw law, Fn &&fn)
{
  switch (law) {
    case BridgeLaw::Paper: return fn(MaugisDiameter{});
    case BridgeLaw::Willett: return fn(Willett{});
    case BridgeLaw::Radius: break;
  }
  return fn(MaugisRadius{});
}

inline const char *bridge_law_name(BridgeLaw law)
{
  return with_bridge_law(law, [](auto policy) { return decltype(policy)::name; });
}

// The law named `name`; false if none is.
inline bool bridge_law_from_name(std::string_view name, BridgeLaw &law)
{
  for (const BridgeLaw l : bridge_laws)
    if (name == bridge_law_name(l)) {
      law = l;
      return true;
    }
  return false;
}

// The law numbered `number` (a restart file's); false if no law has that number.
inline bool bridge_law_from_number(int number, BridgeLaw &law)
{
  for (const BridgeLaw l : bridge_laws)
    if (static_cast<int>(l) == number) {
      law = l;
      return true;
    }
  return false;
}

// "paper, radius or willett", for error messages and docs.
inline std::string bridge_law_choices()
{
  std::string s;
  constexpr int n = sizeof(bridge_laws) / sizeof(bridge_laws[0]);
  for (int k = 0; k < n; k++) {
    if (k) s += k == n - 1 ? " or " : ", ";
    s += bridge_law_name(bridge_laws[k]);
  }
  return s;
}

}    // namespace granular_wet
