/// @file fuzz_experiment_spec.cpp
/// libFuzzer harness for the experiment TOML reader (ParseSpec): any text
/// gives a spec or throws InputError. Relative object files resolve against
/// scenarios/experiments/, as for the committed specs, so the seeds can name
/// the real objects ("../objects/ellipse40.csv").

#include "trigrasp/experiment/spec.hpp"
#include "trigrasp/planner/object.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto spec = trigrasp::experiment::ParseSpec(text, "fuzz.toml", TRIGRASP_SOURCE_DIR "/scenarios/experiments");
    // ParseSpec's documented invariants.
    if (spec.objects.empty() || spec.mu.empty() || spec.methods.empty() || spec.position_error.empty() ||
        spec.magnitude.empty() || spec.engines.empty() || spec.trials < 1) {
      std::abort();
    }
    for (const double mu : spec.mu) {
      if (!(mu > 0.0)) std::abort();
    }
    for (const double e : spec.position_error) {
      if (!(e >= 0.0 && e < 0.5)) std::abort();
    }
  } catch (const trigrasp::InputError&) {
    // Rejected with a message: the expected outcome for bad input.
  }
  return 0;
}
