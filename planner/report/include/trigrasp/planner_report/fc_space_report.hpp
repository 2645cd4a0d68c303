#pragma once
/// @file fc_space_report.hpp
/// What `trigrasp fcspace` prints and writes for one brute-force FC space
/// (ComputeFcSpace): the counts as a small table and as JSON.

#include "trigrasp/planner/fc_space.hpp"

#include <string>

namespace trigrasp {

/// The object and run an FC space report names.
struct FcSpaceRequest {
  std::string label;   ///< Object name (ObjectFileLabel of the source).
  std::string source;  ///< Object file as given.
  int threads = 1;     ///< Threads ComputeFcSpace ran on.
};

/// The counts, their shares and the time, one per line.
std::string FormatFcSpaceReport(const FcSpace& space, const FcSpaceRequest& request);

/// The same as a JSON document (two-space indent; seconds rounded to 1 ns).
std::string FormatFcSpaceJson(const FcSpace& space, const FcSpaceRequest& request);

}  // namespace trigrasp
