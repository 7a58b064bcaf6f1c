// Minimal assertion helpers for the LAMMPS-free law tests (no framework dependency).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace check {
inline int failures = 0;

inline void near(double got, double want, double rtol, double atol, const char *what, int line)
{
  if (!(std::fabs(got - want) <= atol + rtol * std::fabs(want))) {
    std::printf("FAIL line %d: %s: got %.17g, want %.17g (rtol %g, atol %g)\n", line, what, got,
                want, rtol, atol);
    failures++;
  }
}

inline void truth(bool ok, const char *what, int line)
{
  if (!ok) {
    std::printf("FAIL line %d: %s\n", line, what);
    failures++;
  }
}

inline int report(const char *name)
{
  if (failures) std::printf("%s: %d failure(s)\n", name, failures);
  else std::printf("%s: all checks passed\n", name);
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
}    // namespace check

#define CHECK_NEAR(got, want, rtol, atol) check::near((got), (want), (rtol), (atol), #got, __LINE__)
#define CHECK(cond) check::truth((cond), #cond, __LINE__)
