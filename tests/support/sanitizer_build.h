// Whether a test runs in the sanitizer build (scripts/sanitize.sh, where tests/CMakeLists.txt
// defines HELI_SANITIZE_BUILD for every test): the code runs 20 to 200 times slower there,
// so the few long flights and Monte Carlo ensembles fly fewer or shorter runs, each checked
// against the bounds of what it flew; the release build flies them in full (docs/testing.md).
#pragma once

namespace heli {
namespace testing {

#if defined(HELI_SANITIZE_BUILD)
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif

}  // namespace testing
}  // namespace heli
