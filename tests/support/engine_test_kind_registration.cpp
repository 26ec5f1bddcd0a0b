// Linked into clutchopt_with_test_kind (the `clutchopt` CLI plus [[engine_test]]) only.
#include "tests/support/engine_test_kind.hpp"

namespace {
[[maybe_unused]] const bool registered = (clutchopt::testing::RegisterEngineTestKind(), true);
}  // namespace
