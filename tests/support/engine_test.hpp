#pragma once
// Tests that run once in every compiled engine: derive the suite from
// EngineTest (or use it directly), write TEST_P, and instantiate it with
// TRIGRASP_INSTANTIATE_FOR_ENGINES(Suite); the engine's name is the test's
// parameter (Suite/Test.box2d, Suite/Test.bullet).

#include "trigrasp/sim_engines/engines.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace trigrasp::sim {

class EngineTest : public ::testing::TestWithParam<std::string> {
 protected:
  const std::unique_ptr<Engine> engine_ = MakeEngine(GetParam());
};

}  // namespace trigrasp::sim

#define TRIGRASP_INSTANTIATE_FOR_ENGINES(suite)                                                      \
  INSTANTIATE_TEST_SUITE_P(Engines, suite, ::testing::ValuesIn(::trigrasp::sim::AvailableEngines()), \
                           [](const ::testing::TestParamInfo<std::string>& info) { return info.param; })
