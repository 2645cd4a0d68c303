#pragma once
/// @file silhouette.hpp
/// Objects from binary silhouettes (a light object on a dark background,
/// such as the MPEG-7 CE-Shape-1 images, or a dark one on a light
/// background): threshold, take as the background the side that holds most
/// of the image's border, keep the largest component of the other side,
/// fill its holes, trace its outer boundary with sub-pixel accuracy and
/// resample it uniformly by arc length.

#include "trigrasp/planner/object.hpp"
#include "trigrasp/silhouette/png.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace trigrasp {

/// Options of TraceSilhouette and ImportSilhouette.
struct SilhouetteOptions {
  int points = 200;     ///< Samples of the imported object (>= 6).
  int threshold = 128;  ///< A pixel is object when its grey level is >= this (1..255).
  double sigma = 1.0;   ///< Gaussian blur (pixels) before contouring; 0 contours the raw mask.
  bool invert = false;  ///< Take the side that holds most of the border as the object instead.
  /// Trace an object that touches the image border (its outline there is the
  /// image's edge, as in the tight crops of MPEG-7) instead of refusing it.
  bool allow_border = false;
};

/// The most of the image an object may cover (its holes filled): more is a
/// frame or the background, refused.
inline constexpr double kMaxSilhouetteFill = 0.75;

/// The traced outer boundary of a silhouette and pixel measures of the
/// object it came from. Coordinates are pixel units with y flipped to grow
/// upward: a pixel (px, py) of an image of height H has its centre at
/// (px + 0.5, H - py - 0.5). Invariant: contour runs counter-clockwise and
/// does not cross itself.
struct Silhouette {
  std::vector<Eigen::Vector2d> contour;  ///< Dense boundary (marching squares), counter-clockwise.
  long long pixels = 0;                  ///< Pixels of the largest component with its holes filled.
  long long holes_filled = 0;            ///< Background pixels inside it that were filled.
  long long boundary_pixels = 0;         ///< Object pixels with a 4-neighbour outside.
  long long crack_edges = 0;             ///< Pixel edges between the object and the outside.
  int components = 0;                    ///< 8-connected object components found.
  long long other_pixels = 0;            ///< Pixels of the components other than the largest.
  bool dark_object = false;              ///< The object is the dark side (below the threshold).
  long long border_contact = 0;          ///< Pixels of the object on the image's border (allow_border only).
};

/// Throws InputError naming @p source when an option is out of range:
/// points outside [6, kMaxObjectPoints], threshold outside 1..255, sigma
/// outside [0, 20] pixels. Cheap: callers check before decoding an image.
void CheckSilhouetteOptions(const SilhouetteOptions& options, const std::string& source);

/// Thresholds the image (light: grey >= options.threshold); the side that
/// holds most of the image's border pixels is the background (a tie: the
/// dark side), the other the object (options.invert swaps them). Keeps the
/// object side's largest 8-connected component, fills its holes, blurs the
/// mask with a Gaussian of @p options.sigma and traces the 0.5 level with
/// marching squares (saddles resolved by the cell average); the contour of
/// largest area is the outer boundary, rotated to start at its rightmost
/// point. Throws InputError naming @p source, saying what it saw and what to
/// pass, when the object side has no pixel, when its largest component
/// touches the image border (unless options.allow_border) or covers more
/// than kMaxSilhouetteFill of the image with its holes filled, or when an
/// option is out of range.
Silhouette TraceSilhouette(const GreyImage& image, const SilhouetteOptions& options, const std::string& source);

/// The object of a traced silhouette: options.points samples equally spaced
/// in arc length along the contour (ResamplePolygon), with normals estimated
/// by MakeObject from the samples (perpendicular to the central-difference
/// chord; the blur has already smoothed the pixel staircase), named @p name.
/// Throws InputError naming @p source when the contour has fewer points than
/// requested, or for a resampled boundary MakeObject rejects (too few points
/// to keep a narrow gap open, for instance).
Object SilhouetteObject(const Silhouette& silhouette, const SilhouetteOptions& options, const std::string& name,
                        const std::string& source);

/// ReadPng, TraceSilhouette and SilhouetteObject named after the file's
/// stem. Throws InputError for bad options (before reading the file), an
/// unreadable or unsupported PNG, and everything those reject.
Object ImportSilhouette(const std::string& png_path, const SilhouetteOptions& options);

/// A silhouette imported with ImportSilhouetteTrace: the object and the
/// trace it was sampled from.
struct ImportedSilhouette {
  Silhouette trace;
  Object object;
};

/// ImportSilhouette, also returning the trace (its component and pixel
/// counts, which the CSV comment records). Throws as ImportSilhouette.
ImportedSilhouette ImportSilhouetteTrace(const std::string& png_path, const SilhouetteOptions& options);

/// The provenance comment `trigrasp import-silhouette` writes atop the
/// object CSV (FormatObjectCsv): the image's file name, the options, the
/// component and pixel counts of @p imported and how its boundary was
/// traced and sampled, and the units.
std::string SilhouetteCsvComment(const ImportedSilhouette& imported, const SilhouetteOptions& options,
                                 const std::string& png_path);

/// One line on what was imported, for the user: "200 points from 7342
/// pixels of the light object on a dark background, area ... px^2,
/// perimeter ... px", and when the image held more shapes, "the largest of
/// 3 shapes (the other 2: 54 pixels in all)"; no newline.
std::string SilhouetteSummary(const ImportedSilhouette& imported);

}  // namespace trigrasp
