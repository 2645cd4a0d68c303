#pragma once
/// @file arc_certificate.hpp
/// Certified arcs: the arcs of the sample polygon on which the fingers may
/// land, with the certificate extended from the samples to every point of
/// them.
///
/// The engines simulate the polygon through the samples. A contact inside
/// edge u (from sample u to u + 1) has that edge's inward normal; a contact
/// at a vertex may have any normal of the vertex's cone, between the normals
/// of its two edges (a rounded finger rolling over the corner sees all of
/// them). The sample test of the planners uses the samples' own normals, so
/// it says nothing about the points between samples.
///
/// The certificate proves, for every triple of contacts on three arcs,
/// force closure and a Ferrari-Canny quality >= Q (grasp_quality.hpp,
/// ObjectWrenchFrame; Q = 0: force closure alone), by splitting the arcs
/// into boxes, each proven by one of two sound tests:
/// - Lipschitz: the quality is 1-Lipschitz in the wrenches (moving each of
///   the six primitive wrenches by at most e moves every support value of
///   their hull, hence the inscribed radius, by at most e). A box passes
///   when the quality of its centre triple exceeds Q + e + 1e-9, e the
///   largest distance in wrench space from a centre contact to any contact
///   of its piece (bounded by the wrench path length: |dp| / L along an
///   edge, sqrt(1 + |q|^2) per radian of a cone) and 1e-9 far above the
///   rounding of the quality's few dozen operations on O(1) values.
/// - Interval: outward-rounded coordinate enclosures of the wrenches (exact
///   for an edge, whose wrenches are affine in the position; by the extrema
///   of sinusoids for a vertex cone) and the 15-plane bounds of
///   force_closure.hpp prove a box in which every triple is force closure
///   and, with a margin, in which every vertex of the margin's polytope P_Q
///   (margin.hpp) is inside the hull, so that the hull holds the ball of
///   radius Q; they refute a box in which no triple is force closure.
/// A box whose centre triple fails holds a failing triple. A box that
/// neither proves nor fails is split at the piece of the largest radius e
/// (the one that keeps the Lipschitz test from proving it): an arc in half
/// down to ArcOptions::resolution, else the vertices off a short arc, else
/// a cone in half; when that piece cannot be split, the longest arc, then
/// the vertices off a short arc, then the widest cone. Where a box fails,
/// the arcs are trimmed from their ends until none does.

#include "trigrasp/planner/force_closure.hpp"
#include "trigrasp/planner/grasp_quality.hpp"
#include "trigrasp/planner/interval.hpp"
#include "trigrasp/planner/margin.hpp"
#include "trigrasp/planner/object.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace trigrasp {

/// Options of ArcCertifier::Trim.
struct ArcOptions {
  /// Arcs are split down to this length (positions), then vertex cones
  /// are split off and halved down to cone_resolution, before an undecided
  /// box counts as failing.
  double resolution = 1.0 / 32.0;
  double cone_resolution = 1e-3;  ///< Radians.
  /// Bisection steps of the uniform shrink (the first stage of Trim).
  int shrink_steps = 8;
  /// Bisection steps of each end's extension (the second stage).
  int extend_steps = 6;
  /// Sub-boxes bounded over the whole trimming before it gives up.
  long long max_boxes = 4'000'000;
  /// Sub-boxes one check of candidate arcs may bound; a check that needs
  /// more counts as failing (near the boundary of the passing set proofs
  /// need ever smaller boxes, and the trimming would spend its budget there).
  long long round_boxes = 5'000;
};

/// What ArcCertifier::Trim found.
struct ArcCertificate {
  std::array<PositionArc, 3> arcs{};  ///< Certified sub-arcs of the arcs given.
  bool certified = false;             ///< Every triple of contacts on arcs passes (false: no arcs).
  long long boxes = 0;                ///< Sub-boxes bounded.
  int rounds = 0;                     ///< Checks of candidate arcs (1: the arcs given passed).
};

/// A box of the contact space that the certificate could not prove: an arc
/// per finger.
using ArcBox = std::array<PositionArc, 3>;

/// The certificate over arcs of one object's sample polygon, for one
/// predicate (its mu and margin).
class ArcCertifier {
 public:
  /// @p object and @p predicate must outlive the certifier; the predicate
  /// must belong to the object (same size). Throws InputError otherwise.
  ArcCertifier(const Object& object, const GraspPredicate& predicate);

  /// Coordinate intervals enclosing the primitive wrenches (ObjectWrenchFrame)
  /// of every contact on @p arc: each edge point with its edge normal, each
  /// vertex in the closed arc with every normal of its cone.
  WrenchEnclosure Enclose(const PositionArc& arc) const;

  /// The contact the engines make at position s: the edge point with the
  /// edge's normal, or at a vertex (integer s) the bisector of its cone.
  Contact ContactAt(double s) const;

  /// The boxes of arcs[0] x arcs[1] x arcs[2] that the certificate cannot
  /// prove: splitting the piece of the largest Lipschitz radius (an arc in
  /// half, at a sample where it spans more than an edge, down to
  /// options.resolution; else the vertices off a short arc, each vertex
  /// with its cone and the rest with edge normals only; else its cone in
  /// half down to options.cone_resolution), or when it cannot be split the
  /// longest arc, a short arc's vertices, the widest cone, until every box
  /// is proven or refuted or cannot be split. Stops after @p max_leaves
  /// failing boxes or when @p boxes (boxes bounded, accumulated) reaches
  /// options.max_boxes (then the arcs given are returned as one failing
  /// box). Empty: every triple of contacts on the arcs passes.
  std::vector<ArcBox> FailingBoxes(const ArcBox& arcs, const ArcOptions& options, int max_leaves,
                                   long long& boxes) const;

  /// Certified sub-arcs of @p arcs. Checking is monotone (every sub-box of
  /// a proven box is proven), so: if the arcs fail, an anchor point on each
  /// arc (the three middles, or else the first triple of points within half
  /// an edge of them that passes, nearest first), the smallest uniform
  /// shrink of the three about their anchors that passes (bisection), then
  /// each of the six ends extended back as far as it passes with the others
  /// fixed (bisection, once round). A check that needs more than
  /// options.round_boxes boxes (or what is left of options.max_boxes)
  /// counts as failing. Not certified when no anchor triple passes.
  ///
  /// @p memory, when given, holds Trim's tables (what it knows of each node
  /// box of its subdivision) and keeps their storage for the next Trim that
  /// is given it: a caller that certifies grasp after grasp on one thread
  /// then does not take (and fault in) new memory for each. Trim empties it
  /// first, so the result is the same with or without it. One Trim at a
  /// time per memory.
  class TrimMemory;
  ArcCertificate Trim(const ArcBox& arcs, const ArcOptions& options = {}, TrimMemory* memory = nullptr) const;

  /// The inward normal angle of edge u (from sample u to u + 1).
  double EdgeNormal(int u) const { return edge_theta_[static_cast<size_t>(u)]; }
  /// The cone of normals at vertex v: [lo, hi] with hi - lo in [0, pi).
  RealInterval VertexCone(int v) const;

 private:
  struct PieceCache;
  struct Piece;
  WrenchEnclosure EncloseSegment(int u, double t0, double t1) const;
  WrenchEnclosure EncloseCone(int v, const RealInterval& cone) const;
  WrenchEnclosure EnclosePointContact(const Eigen::Vector2d& p, double theta) const;
  WrenchEnclosure EncloseCached(const PositionArc& arc, const PieceCache* cache, bool cones) const;
  WrenchEnclosure EnclosePiece(const Piece& piece, const PieceCache* cache) const;
  struct PieceBound;
  PieceBound BoundPiece(const Piece& piece) const;
  // kAllPass: every triple of the box passes; kNonePass: some triple of it
  // fails (every one when the bounds refute it, or its centre triple).
  // @p first_shift: the margin shift to bound first, set to the one that
  // failed (the verdict does not depend on it).
  BoxVerdict Decide(const std::array<Piece, 3>& box, const std::array<const PieceCache*, 3>& caches,
                    const std::array<PieceBound*, 3>& bounds, std::size_t& first_shift) const;
  Contact Centre(const Piece& piece, double& radius) const;
  double ConeSpeed(int v) const;
  // @p bounds: BoundPiece of each piece of @p box (Decide completes them);
  // @p first_shift: Decide's.
  void Collect(const std::array<Piece, 3>& box, const std::array<const PieceCache*, 3>& caches,
               const std::array<PieceBound*, 3>& bounds, const ArcOptions& options, int max_leaves, long long& boxes,
               std::vector<ArcBox>& out, std::size_t& first_shift) const;
  // Trim's search over its node tree, in named steps (arc_certificate.cpp).
  class TrimSearch;

  const Object* object_ = nullptr;
  double phi_ = 0.0;
  double min_quality_ = 0.0;
  std::vector<Eigen::Vector3d> shifts_;  // the vertices of P_Q (GraspPredicate::shifts)
  WrenchFrame frame_;
  double axis_angle_ = 0.0;  // the angle of frame_.axis
  std::vector<double> edge_theta_;
  std::vector<RealInterval> cones_;  // VertexCone of each vertex
  std::vector<double> edge_path_;    // prefix sums of the wrench path (Centre)
  std::vector<double> cone_path_;
};

/// The storage of ArcCertifier::Trim's tables, to reuse from one Trim to
/// the next (see Trim). Empty until a Trim fills it.
class ArcCertifier::TrimMemory {
 public:
  TrimMemory();
  ~TrimMemory();
  TrimMemory(TrimMemory&&) noexcept;
  TrimMemory& operator=(TrimMemory&&) noexcept;

 private:
  friend class ArcCertifier;
  struct Tables;
  std::unique_ptr<Tables> tables_;
};

/// The certified arcs of a grasp: its sample arcs (SampleArc of I, J, K),
/// trimmed by ArcCertifier over @p predicate.
ArcCertificate CertifyArcs(const Object& object, const GraspPredicate& predicate, const CyclicInterval& I,
                           const CyclicInterval& J, const CyclicInterval& K, const ArcOptions& options = {});

}  // namespace trigrasp
