/// @file fuzz_object_csv.cpp
/// libFuzzer harness for the object CSV reader (ParseObjectCsv): any text
/// either gives an Object that satisfies MakeObject's invariants or throws
/// InputError; anything else (another exception, a sanitizer report, a
/// hang) is a bug.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/object_io.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const trigrasp::Object object = trigrasp::ParseObjectCsv(text, "fuzz.csv");
    // An accepted object keeps MakeObject's invariants...
    if (object.size() < 6 || object.theta.size() != object.points.size()) std::abort();
    for (size_t i = 0; i < object.points.size(); ++i) {
      if (!object.points[i].allFinite() || !std::isfinite(object.theta[i])) std::abort();
    }
    // ...and FormatObjectCsv writes it back to text that reads as the same object.
    const trigrasp::Object again = trigrasp::ParseObjectCsv(trigrasp::FormatObjectCsv(object), "fuzz-roundtrip.csv");
    if (again.points != object.points || again.theta != object.theta) std::abort();
  } catch (const trigrasp::InputError&) {
    // Rejected with a message: the expected outcome for bad input.
  }
  return 0;
}
