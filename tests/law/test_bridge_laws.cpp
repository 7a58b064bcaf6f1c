// The capillary laws by name and number (law/bridge_laws.h): every law round-trips, the
// numbers that restart files hold stay what they were, and the map hands out the policy of
// the law asked for.
#include "check.h"
#include "law/bridge_laws.h"

#include <string>
#include <string_view>

using namespace granular_wet;

namespace {

// the force of the policy with_bridge_law picks, at one gap
double force_of(BridgeLaw law, double h)
{
  return with_bridge_law(law, [h](auto policy) {
    using L = decltype(policy);
    return L::force(1.0, h, L::decay(1e-3, 0.25));
  });
}

}    // namespace

int main()
{
  for (const BridgeLaw l : bridge_laws) {
    BridgeLaw back = BridgeLaw::Radius;
    CHECK(bridge_law_from_name(bridge_law_name(l), back) && back == l);
    CHECK(bridge_law_from_number(static_cast<int>(l), back) && back == l);
  }
  // (restart files written since round 1 hold these numbers)
  CHECK(static_cast<int>(BridgeLaw::Paper) == 0 && static_cast<int>(BridgeLaw::Radius) == 1 &&
             static_cast<int>(BridgeLaw::Willett) == 2);
  CHECK(std::string_view(bridge_law_name(default_bridge_law)) == "radius");
  CHECK(std::string_view(bridge_law_name(BridgeLaw::Paper)) == "paper");
  CHECK(std::string_view(bridge_law_name(BridgeLaw::Willett)) == "willett");
  BridgeLaw none = BridgeLaw::Willett;
  CHECK(!bridge_law_from_name("Radius", none) && !bridge_law_from_name("", none));
  CHECK(!bridge_law_from_number(3, none) && !bridge_law_from_number(-1, none));
  CHECK(none == BridgeLaw::Willett);    // (a failed lookup leaves its argument alone)
  CHECK(bridge_law_choices() == "paper, radius or willett");

  for (double h : {1e-3, 0.02, 0.1}) {
    CHECK_NEAR(force_of(BridgeLaw::Paper, h), MaugisDiameter::force(1.0, h, MaugisDiameter::decay(1e-3, 0.25)), 0.0, 0.0);
    CHECK_NEAR(force_of(BridgeLaw::Radius, h), MaugisRadius::force(1.0, h, MaugisRadius::decay(1e-3, 0.25)), 0.0, 0.0);
    CHECK_NEAR(force_of(BridgeLaw::Willett, h), Willett::force(1.0, h, Willett::decay(1e-3, 0.25)), 0.0, 0.0);
  }
  // the three laws differ at a finite gap, so the checks above tell them apart
  CHECK(force_of(BridgeLaw::Paper, 0.02) != force_of(BridgeLaw::Radius, 0.02));
  CHECK(force_of(BridgeLaw::Willett, 0.02) != force_of(BridgeLaw::Radius, 0.02));
  return check::report("test_bridge_laws");
}
