// Deliberately breaks the fixed-memory rules: the check must reject this object.
#include <cstdlib>
#include <new>

void* skyray_rule_probe_alloc(std::size_t n) {
  void* p = std::malloc(n);
  int* q = new int(3);
  delete q;
  return p;
}
