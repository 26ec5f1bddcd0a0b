// A numeric setting's documented range written out as text in a test, independently of the
// code that checks it: where the key stands (a sub-table or the method it belongs to; ""
// when neither), the key, a value just below the lower end, the lower end, the upper end, a
// value just above, and the range as the refusal's "allowed ..." says it. The tests refuse
// both outside values and accept both ends.
#pragma once

namespace clutchopt::testing {

struct RangeEdges {
  const char* table;
  const char* key;
  const char* below;
  const char* lower;
  const char* upper;
  const char* above;
  const char* allowed;
};

}  // namespace clutchopt::testing
