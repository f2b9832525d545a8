// The C++ runtime the flight library needs on the microcontroller, without a heap: the
// virtual destructors' deleting variants name operator delete, never called (nothing is
// allocated), and a pure virtual call cannot happen in a constructed object.  Both end the
// run if they ever do; defining them here keeps libstdc++'s (and malloc's) out of the image.
#include <cstddef>

#include "firmware/mcu/semihosting.h"

void operator delete(void*) noexcept {
  heli_semihosting_write0("operator delete called: the firmware has no heap\n");
  heli_semihosting_exit(1);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }

extern "C" void __cxa_pure_virtual() {
  heli_semihosting_write0("pure virtual call\n");
  heli_semihosting_exit(1);
}
