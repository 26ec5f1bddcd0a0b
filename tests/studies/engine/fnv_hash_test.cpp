// studies/engine/fnv_hash.hpp: Fnv1a64Hex against the published FNV-1a 64-bit test vectors
// (Fowler, Noll, Vo: the FNV test suite at isthe.com/chongo/tech/comp/fnv, also in
// draft-eastlake-fnv): the offset basis for "", "a", "b", "foobar", and a byte above 0x7F
// hashed as unsigned (0xff: computed by hand from the offset basis and the prime 0x100000001b3).
#include <catch2/catch.hpp>

#include <string>

#include "studies/engine/fnv_hash.hpp"

namespace studies_fnv_hash_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::engine::Fnv1a64Hex;

TEST_CASE("Fnv1a64Hex gives the published FNV-1a 64-bit vectors", "[fnv_hash]") {
  CHECK(Fnv1a64Hex("") == "cbf29ce484222325");  // the offset basis
  CHECK(Fnv1a64Hex("a") == "af63dc4c8601ec8c");
  CHECK(Fnv1a64Hex("b") == "af63df4c8601f1a5");
  CHECK(Fnv1a64Hex("foobar") == "85944171f73967e8");
  CHECK(Fnv1a64Hex("\xff") == "af64724c8602eb6e");  // a byte as unsigned char, not sign-extended
  CHECK(Fnv1a64Hex(std::string("a\0b", 3)) != Fnv1a64Hex("ab"));  // every byte counts, NUL too
  CHECK(Fnv1a64Hex("").size() == 16);
}

}  // namespace studies_fnv_hash_test
