#include "pourplan/common/error.h"

#include <cstdio>
#include <cstdlib>

namespace pourplan {

void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "pourplan: invariant failed: %s at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace pourplan
