#pragma once
/// @file plan_figures.hpp
/// Figures like the paper's, as SVG text written by hand (no dependency
/// beyond the planner): the four P_pn partitions (Fig. 5), T_pn with C as grey
/// levels and the cells used by the grasps (Fig. 6 and 9), and the object with
/// its independent regions and friction cones (Fig. 7 and 10). Coordinates are
/// printed with two decimals, so the same input gives the same bytes.

#include "trigrasp/planner/independent_regions.hpp"
#include "trigrasp/planner/object.hpp"
#include "trigrasp/planner/partition.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp {

/// A run of equal values in one row of an n x n row-major matrix: entries
/// (row, col), ..., (row, col + length - 1) all hold value. Invariant:
/// length >= 1 and col + length <= n.
struct MatrixSpan {
  int row = 0;     ///< 0-based row (the first index of the matrix).
  int col = 0;     ///< 0-based first column of the run.
  int length = 0;  ///< Entries in the run.
  int value = 0;   ///< The common value.
};

/// Run-length encoding of each row of an n x n row-major matrix, in row then
/// column order; the spans cover every entry exactly once and two adjacent
/// spans of a row never hold the same value. Throws InputError unless
/// values.size() == n * n and n >= 1.
std::vector<MatrixSpan> RunLengthRows(const std::vector<int>& values, int n);

/// The grey level of a T_pn index C as "#rrggbb": black for C = 0 through
/// white for C = 4 (Fig. 6). Throws InputError for C outside 0..4.
std::string TpnGrey(int c);

/// Fig. 5: the four partitions P_pn in a 2 x 2 grid, in the order of
/// @p primitives (one (c_i, c_j) pair per panel); odd pairs white, even
/// black, uncertain grey; i on the horizontal axis, j upwards, 1-based ticks.
/// Throws InputError unless each matrix has n * n entries.
std::string RenderPpnSvg(const std::array<std::vector<PairClass>, 4>& classes,
                         const std::array<std::array<Primitive, 2>, 4>& primitives, int n, const std::string& title);

/// Fig. 6 and 9: T_pn with C (n x n row-major, as ComputeDenseC) as grey
/// levels, i on the horizontal axis and j upwards with 1-based ticks. The
/// cell each grasp grew from (grasp.cell_index into partition.cells) is
/// outlined solid and its I x J rectangle dashed, in the grasp's color
/// (GraspColor of its rank), labelled "Grasp r" for rank r = 1, 2, ... Both
/// may wrap past sample n and are then drawn in pieces. A grasp with
/// cell_index -1 (a planner without cells) gets its I x J rectangle only.
/// Throws InputError when dense_c does not have n * n entries or a cell
/// index is out of range.
std::string RenderTpnSvg(const std::vector<std::uint8_t>& dense_c, const Partition& partition,
                         const std::vector<IndependentRegions>& grasps, const std::string& title);

/// Fig. 7 and 10: the object outline with its samples (every few labelled
/// with its 1-based index), the regions I, J and K highlighted in
/// RegionColor(0..2), and at the middle sample of each region its friction
/// cone: a filled triangle with the apex at the contact, sides at
/// theta -+ atan(mu) around the inward normal, and the id "cone-I", "cone-J"
/// or "cone-K". The y axis points up as in the paper. Throws InputError for
/// bad mu or a region with no samples.
std::string RenderRegionsSvg(const Object& object, double mu, const IndependentRegions& grasp,
                             const std::string& title);

/// Color of region 0 (I), 1 (J) or 2 (K) in RenderRegionsSvg.
std::string RegionColor(int region);

/// Color of the grasp of rank r (0-based) in RenderTpnSvg; cycles.
std::string GraspColor(int rank);

}  // namespace trigrasp
