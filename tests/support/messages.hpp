#pragma once
// The message of a refused input, for the tests that check it word for word.

#include "trigrasp/planner/object.hpp"

#include <string>

namespace trigrasp::testing {

/// The message of the InputError @p f throws ("" when it does not throw).
template <class F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace trigrasp::testing
