/// @file fuzz_cli_numbers.cpp
/// libFuzzer harness for the command-line value parsers: --contacts
/// (ParseContacts), the numeric options (ParseNumber) and --mu
/// (ParsePositiveNumber).
/// Each either returns finite values or throws InputError.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/sim_report/simulate_report.hpp"
#include "trigrasp/support/option_values.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    for (const double s : trigrasp::sim::ParseContacts(text)) {
      if (!std::isfinite(s)) std::abort();
    }
  } catch (const trigrasp::InputError&) {}
  try {
    if (!std::isfinite(trigrasp::ParseNumber("--magnitude", text))) std::abort();
  } catch (const trigrasp::InputError&) {}
  try {
    const double mu = trigrasp::ParsePositiveNumber("--mu", text);
    if (!std::isfinite(mu) || !(mu > 0.0)) std::abort();
  } catch (const trigrasp::InputError&) {}
  return 0;
}
