// Deliberate violations for the no-allocation link check (never part of the firmware): each
// canary target compiles one of them in, and its test expects the link to fail on it.

#include <stddef.h>

#if defined(CANARY_NEW)
int* canaryNew() {
  return new int(42);
}
#elif defined(CANARY_MALLOC)
extern "C" void* malloc(size_t);
void* canaryMalloc() {
  return malloc(16);
}
#elif defined(CANARY_VECTOR)
#include <vector>
int canaryVector() {
  std::vector<int> v;
  v.push_back(1);
  return v[0];
}
#endif
