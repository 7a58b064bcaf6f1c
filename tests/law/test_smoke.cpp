#include "check.h"
#include "law/kernel.h"
int main() { CHECK(granular_wet::pair_state_size == 8); return check::report("smoke"); }
