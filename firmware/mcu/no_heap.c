/* The firmware has no heap.  Eigen's blocked triangular solve (the EKF's LLT solves) names
 * aligned_malloc on a branch for matrices above EIGEN_STACK_ALLOCATION_LIMIT (128 KB),
 * which the flight library's fixed sizes never take; these definitions stand in for
 * newlib's allocator (whose state would take 1 KiB of RAM) and end the run if anything
 * ever allocates, so that a replay that finishes proves that nothing did. */
#include <stddef.h>

#include "firmware/mcu/semihosting.h"

static void NoHeap(void) {
  heli_semihosting_write0("HEAP USED: the firmware has no heap\n");
  heli_semihosting_exit(1);
}

void* malloc(size_t bytes) {
  (void)bytes;
  NoHeap();
  return NULL;
}
void free(void* p) {
  if (p != NULL) NoHeap();
}
void* calloc(size_t count, size_t bytes) {
  (void)count, (void)bytes;
  NoHeap();
  return NULL;
}
void* realloc(void* p, size_t bytes) {
  (void)p, (void)bytes;
  NoHeap();
  return NULL;
}
void* _sbrk(ptrdiff_t increment) {
  (void)increment;
  NoHeap();
  return (void*)-1;
}
