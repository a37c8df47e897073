// Tests that take tens of seconds under the sanitizers, where shorter tests already run the
// same code: the build with AddressSanitizer (KURMET_SANITIZE) skips them, the Release suite
// runs them (scripts/test runs both).
#pragma once

#include <gtest/gtest.h>

#if defined(__SANITIZE_ADDRESS__)
#define KURMET_RELEASE_ONLY(covered_by) \
  GTEST_SKIP() << "slow under the sanitizers; there " covered_by " runs the same code"
#else
#define KURMET_RELEASE_ONLY(covered_by) static_cast<void>(0)
#endif
