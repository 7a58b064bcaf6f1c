// GRANULAR-WET: lets GCC vectorise the block law. Include it FIRST in a translation unit that
// runs contact_block() (law/contact_block.h): it applies to the functions defined after it.
//
// The block loop vectorises only if GCC may if-convert the law's selects, i.e. compute a
// division, square root or product on every lane and keep the lanes it needs. Under GCC's
// default -ftrapping-math it may not (such an operation could raise a floating-point
// exception), so the loop stays scalar and runs about 3x slower (bench/contact_block_speed.cpp).
// LAMMPS runs with floating-point exceptions masked, and no value changes. A pragma rather than
// a build flag, so that the plugin and an in-tree LAMMPS build get it alike; clang assumes it
// by default.
//
// -fno-math-errno is needed too (sqrt that sets errno is a branch to a library call), and no
// pragma can set it: the plugin's CMakeLists.txt passes it; an in-tree build must add it to
// CMAKE_CXX_FLAGS, or this warns. Values do not change (sqrt of a negative is NaN either way).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#if (defined(__GNUC__) || defined(__clang__)) && !defined(__NO_MATH_ERRNO__)
#warning "GRANULAR-WET: compile with -fno-math-errno (e.g. cmake -D CMAKE_CXX_FLAGS=-fno-math-errno): without it the contact law cannot be vectorised and runs about 3x slower"
#endif
