#include "FuzzSupport.h"

#include <cstdio>

namespace btit::fuzz {

void violated(const std::string& what) {
  std::fprintf(stderr, "btit fuzz: contract violated: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace btit::fuzz
