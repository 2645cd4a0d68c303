#include "trigrasp/planner/partition_quality.hpp"

#include <chrono>
#include <string>

namespace trigrasp {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<std::uint8_t> ExpandCellC(const Partition& partition) {
  const int n = partition.n;
  const size_t nn = static_cast<size_t>(n) * static_cast<size_t>(n);
  std::vector<std::uint8_t> out(nn, 0);
  std::vector<std::uint8_t> hits(nn, 0);
  auto set = [&](int i, int j, int c) {
    const size_t x = static_cast<size_t>(i) * n + j;
    out[x] = static_cast<std::uint8_t>(c);
    if (hits[x] < 255) ++hits[x];
  };
  for (const Cell& cell : partition.cells) {
    const bool diagonal = cell.i == cell.j;
    for (int a = 0; a < cell.i.count; ++a) {
      for (int b = 0; b < cell.j.count; ++b) {
        const int i = cell.i.at(a, n), j = cell.j.at(b, n);
        if (i == j) continue;
        set(i, j, cell.c);
        if (!diagonal) set(j, i, cell.c);  // the mirrored half of T_pn
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const int h = hits[static_cast<size_t>(i) * n + j];
      if (h != 1) {
        throw InputError("partition cells cover pair (" + std::to_string(i + 1) + ", " + std::to_string(j + 1) + ") " +
                         std::to_string(h) + " times, expected once");
      }
    }
  }
  return out;
}

PartitionQuality ComparePartition(const Partition& partition, const std::vector<std::uint8_t>& dense_c,
                                  const FcSpace& space) {
  const int n = partition.n;
  const size_t nn = static_cast<size_t>(n) * static_cast<size_t>(n);
  if (space.n != n || dense_c.size() != nn || space.pair_thirds.size() != nn) {
    throw InputError("partition quality: sizes disagree (partition n=" + std::to_string(n) + ", FC space n=" +
                     std::to_string(space.n) + ", dense C " + std::to_string(dense_c.size()) + " entries)");
  }
  const std::vector<std::uint8_t> cell_c = ExpandCellC(partition);
  PartitionQuality q;
  q.n = n;
  q.mu = partition.mu;
  q.cells = static_cast<int>(partition.cells.size());
  q.runs = static_cast<int>(partition.runs.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const size_t x = static_cast<size_t>(i) * n + j;
      const PairVerdict v{i, j, dense_c[x], cell_c[x], space.pair_thirds[x]};
      const bool admits = v.thirds > 0;
      ++q.pairs;
      if (admits) ++q.admitting;
      if (v.c >= 1) {
        ++q.marked;
        if (admits) {
          ++q.marked_sound;
        } else {
          q.wrong.push_back(v);
        }
      }
      if (v.cell_c >= 1) {
        ++q.cell_marked;
        if (admits) {
          ++q.cell_marked_sound;
        } else {
          q.wrong_cell.push_back(v);
        }
      }
      if (v.c != v.cell_c) ++q.cell_mismatch;
    }
  }
  q.soundness = q.marked > 0 ? static_cast<double>(q.marked_sound) / static_cast<double>(q.marked) : 1.0;
  q.completeness = q.admitting > 0 ? static_cast<double>(q.marked_sound) / static_cast<double>(q.admitting) : 1.0;
  return q;
}

PartitionQuality MeasurePartitionQuality(const Object& object, double mu, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const Partition partition = ComputePartition(object, mu);
  const double partition_seconds = SecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> dense = ComputeDenseC(object, partition);
  const double dense_seconds = SecondsSince(t1);
  const FcSpace space = ComputeFcSpace(object, mu, threads);
  PartitionQuality q = ComparePartition(partition, dense, space);
  q.brute_seconds = space.seconds;
  q.partition_seconds = partition_seconds;
  q.dense_seconds = dense_seconds;
  return q;
}

}  // namespace trigrasp
