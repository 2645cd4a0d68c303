#include "trigrasp/silhouette/silhouette.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/planar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace trigrasp {
namespace {

constexpr double kLevel = 0.5;

struct Segment {
  long long from = 0;  // edge id where it starts
  long long to = 0;    // edge id where it ends
};

// The scalar field on a padded grid and its marching-squares contours.
class Contourer {
 public:
  Contourer(std::vector<double> f, int width, int height) : f_(std::move(f)), w_(width), h_(height) {}

  std::vector<std::vector<Eigen::Vector2d>> Loops() const {
    std::vector<Segment> segments;
    for (int y = 0; y + 1 < h_; ++y) {
      for (int x = 0; x + 1 < w_; ++x) CellSegments(x, y, segments);
    }
    std::unordered_map<long long, size_t> starting;
    starting.reserve(segments.size() * 2);
    for (size_t s = 0; s < segments.size(); ++s) starting.emplace(segments[s].from, s);
    std::vector<bool> used(segments.size(), false);
    std::vector<std::vector<Eigen::Vector2d>> loops;
    for (size_t s0 = 0; s0 < segments.size(); ++s0) {
      if (used[s0]) continue;
      std::vector<Eigen::Vector2d> loop;
      size_t s = s0;
      while (!used[s]) {
        used[s] = true;
        loop.push_back(Crossing(segments[s].from));
        const auto next = starting.find(segments[s].to);
        if (next == starting.end()) throw std::logic_error("marching squares: open contour");
        s = next->second;
      }
      if (s != s0) throw std::logic_error("marching squares: contours merge");
      loops.push_back(std::move(loop));
    }
    return loops;
  }

 private:
  double At(int x, int y) const { return f_[static_cast<size_t>(y) * w_ + x]; }
  long long HorizontalEdge(int x, int y) const { return 2LL * (static_cast<long long>(y) * w_ + x); }
  long long VerticalEdge(int x, int y) const { return 2LL * (static_cast<long long>(y) * w_ + x) + 1; }

  // Where the level crosses an edge, interpolated linearly from its
  // canonical first end, so both cells sharing the edge agree bit for bit.
  Eigen::Vector2d Crossing(long long id) const {
    const long long node = id / 2;
    const int x = static_cast<int>(node % w_), y = static_cast<int>(node / w_);
    const bool vertical = id % 2 == 1;
    const double fa = At(x, y), fb = vertical ? At(x, y + 1) : At(x + 1, y);
    const double t = std::clamp((kLevel - fa) / (fb - fa), 1e-9, 1.0 - 1e-9);
    return vertical ? Eigen::Vector2d(x, y + t) : Eigen::Vector2d(x + t, y);
  }

  void CellSegments(int x, int y, std::vector<Segment>& out) const {
    // Corners in cyclic order; edge k joins corner k and corner k + 1.
    const std::array<Eigen::Vector2d, 4> corner = {Eigen::Vector2d(x, y), Eigen::Vector2d(x + 1, y),
                                                   Eigen::Vector2d(x + 1, y + 1), Eigen::Vector2d(x, y + 1)};
    const std::array<double, 4> v = {At(x, y), At(x + 1, y), At(x + 1, y + 1), At(x, y + 1)};
    const std::array<long long, 4> edge = {HorizontalEdge(x, y), VerticalEdge(x + 1, y), HorizontalEdge(x, y + 1),
                                           VerticalEdge(x, y)};
    std::array<bool, 4> in{};
    int inside = 0;
    for (int k = 0; k < 4; ++k) {
      in[static_cast<size_t>(k)] = v[static_cast<size_t>(k)] > kLevel;
      inside += in[static_cast<size_t>(k)];
    }
    if (inside == 0 || inside == 4) return;
    auto emit = [&](int ea, int eb) {
      Segment s{edge[static_cast<size_t>(ea)], edge[static_cast<size_t>(eb)]};
      // Orient so the inside lies to the right (in image coordinates, y
      // down): after flipping y the contour runs counter-clockwise.
      const Eigen::Vector2d a = Crossing(s.from), b = Crossing(s.to);
      const Eigen::Vector2d p_in =
          in[static_cast<size_t>(ea)] ? corner[static_cast<size_t>(ea)] : corner[static_cast<size_t>((ea + 1) % 4)];
      const Eigen::Vector2d d = b - a, r = p_in - a;
      if (Cross(d, r) > 0) std::swap(s.from, s.to);
      out.push_back(s);
    };
    const bool saddle = inside == 2 && in[0] == in[2];
    if (saddle) {
      // Resolve by the cell average: cut off the corners whose state differs
      // from the centre's.
      const bool centre_in = 0.25 * (v[0] + v[1] + v[2] + v[3]) > kLevel;
      for (int k = 0; k < 4; ++k) {
        if (in[static_cast<size_t>(k)] != centre_in) emit((k + 3) % 4, k);
      }
      return;
    }
    int crossing[2] = {0, 0}, count = 0;
    for (int k = 0; k < 4; ++k) {
      if (in[static_cast<size_t>(k)] != in[static_cast<size_t>((k + 1) % 4)]) crossing[count++] = k;
    }
    emit(crossing[0], crossing[1]);
  }

  std::vector<double> f_;
  int w_ = 0;
  int h_ = 0;
};

bool OnBorder(int x, int y, int w, int h) { return x == 0 || y == 0 || x == w - 1 || y == h - 1; }

std::vector<double> GaussianKernel(double sigma) {
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> k(static_cast<size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    k[static_cast<size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += k[static_cast<size_t>(i + radius)];
  }
  for (double& w : k) w /= sum;
  return k;
}

void Blur(std::vector<double>& f, int w, int h, double sigma) {
  const std::vector<double> k = GaussianKernel(sigma);
  const int r = static_cast<int>(k.size() / 2);
  std::vector<double> tmp(f.size(), 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int d = -r; d <= r; ++d) {
        const int xx = x + d;
        if (xx >= 0 && xx < w) s += k[static_cast<size_t>(d + r)] * f[static_cast<size_t>(y) * w + xx];
      }
      tmp[static_cast<size_t>(y) * w + x] = s;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int d = -r; d <= r; ++d) {
        const int yy = y + d;
        if (yy >= 0 && yy < h) s += k[static_cast<size_t>(d + r)] * tmp[static_cast<size_t>(yy) * w + x];
      }
      f[static_cast<size_t>(y) * w + x] = s;
    }
  }
}

}  // namespace

void CheckSilhouetteOptions(const SilhouetteOptions& options, const std::string& source) {
  if (options.points < 6 || options.points > kMaxObjectPoints) {
    throw InputError(source + ": --points must be in [6, " + std::to_string(kMaxObjectPoints) + "], got " +
                     std::to_string(options.points));
  }
  if (options.threshold < 1 || options.threshold > 255) {
    throw InputError(source + ": threshold must be in 1..255, got " + std::to_string(options.threshold));
  }
  if (!std::isfinite(options.sigma) || options.sigma < 0 || options.sigma > 20) {
    std::ostringstream m;
    m << source << ": blur sigma must be in [0, 20] pixels, got " << options.sigma;
    throw InputError(m.str());
  }
}

namespace {

// The 8-connected components of the pixels where @p object_side holds, and
// the largest of them.
struct Components {
  std::vector<int> label;  // per pixel: its component, from 1; 0 for the other side
  int count = 0, best = 0;
  long long best_size = 0, object_pixels = 0;
};

template <class Side>
Components LabelComponents(const Side& object_side, int w, int h) {
  const size_t npix = static_cast<size_t>(w) * h;
  Components c;
  c.label.assign(npix, 0);
  std::vector<int>& label = c.label;
  std::vector<size_t> stack;
  int& components = c.count;
  for (size_t p0 = 0; p0 < npix; ++p0) {
    if (label[p0] != 0 || !object_side(p0)) continue;
    ++components;
    long long size = 0;
    label[p0] = components;
    stack.assign(1, p0);
    while (!stack.empty()) {
      const size_t p = stack.back();
      stack.pop_back();
      ++size;
      const int x = static_cast<int>(p % w), y = static_cast<int>(p / w);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const size_t q = static_cast<size_t>(yy) * w + xx;
          if (label[q] == 0 && object_side(q)) {
            label[q] = components;
            stack.push_back(q);
          }
        }
      }
    }
    c.object_pixels += size;
    if (size > c.best_size) {
      c.best_size = size;
      c.best = components;
    }
  }
  return c;
}

// Where the largest component touches the image border: pixels on the top,
// bottom, left and right edges, and in all (each pixel once, the corners too).
struct BorderTouch {
  std::array<long long, 4> side{};  // top, bottom, left, right
  long long total = 0;
};

BorderTouch TouchOfBorder(const std::vector<int>& label, int best, int w, int h) {
  BorderTouch t;
  std::array<long long, 4>& contact = t.side;
  for (int x = 0; x < w; ++x) {
    contact[0] += label[static_cast<size_t>(x)] == best;
    contact[1] += label[static_cast<size_t>(h - 1) * w + x] == best;
  }
  for (int y = 0; y < h; ++y) {
    contact[2] += label[static_cast<size_t>(y) * w] == best;
    contact[3] += label[static_cast<size_t>(y) * w + w - 1] == best;
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) t.total += OnBorder(x, y, w, h) && label[static_cast<size_t>(y) * w + x] == best;
  }
  return t;
}

// Fill holes: the outside is the background 4-connected to the border of
// an image padded by one pixel. Returns the outside mask of the padded
// image ((w + 2) x (h + 2)).
std::vector<std::uint8_t> OutsideOf(const std::vector<int>& label, int best, int w, int h) {
  const int pw = w + 2, ph = h + 2;
  std::vector<std::uint8_t> solid(static_cast<size_t>(pw) * ph, 0), outside(solid.size(), 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      solid[static_cast<size_t>(y + 1) * pw + x + 1] = label[static_cast<size_t>(y) * w + x] == best;
  }
  std::vector<size_t> stack(1, 0);
  outside[0] = 1;
  while (!stack.empty()) {
    const size_t p = stack.back();
    stack.pop_back();
    const int x = static_cast<int>(p % pw), y = static_cast<int>(p / pw);
    const std::array<std::array<int, 2>, 4> nb = {{{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}}};
    for (const auto& c : nb) {
      if (c[0] < 0 || c[1] < 0 || c[0] >= pw || c[1] >= ph) continue;
      const size_t q = static_cast<size_t>(c[1]) * pw + c[0];
      if (!outside[q] && !solid[q]) {
        outside[q] = 1;
        stack.push_back(q);
      }
    }
  }
  return outside;
}

// Contour the (blurred) filled mask at level 0.5 on a grid of pixel centres:
// the loop of the largest area, counter-clockwise, from its rightmost point.
std::vector<Eigen::Vector2d> TraceContour(const std::vector<std::uint8_t>& outside, int w, int h, double sigma,
                                          const std::string& source) {
  const int pw = w + 2;
  const int pad = static_cast<int>(std::ceil(3.0 * sigma)) + 2;
  const int gw = w + 2 * pad, gh = h + 2 * pad;
  std::vector<double> field(static_cast<size_t>(gw) * gh, 0.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      field[static_cast<size_t>(y + pad) * gw + x + pad] = outside[static_cast<size_t>(y + 1) * pw + x + 1] ? 0.0 : 1.0;
    }
  }
  if (sigma > 0) Blur(field, gw, gh, sigma);
  const auto loops = Contourer(std::move(field), gw, gh).Loops();
  double best_area = 0.0;
  std::vector<Eigen::Vector2d> contour;
  for (const auto& loop : loops) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(loop.size());
    for (const auto& g : loop) {
      const Eigen::Vector2d p(g.x() - pad + 0.5, h - (g.y() - pad + 0.5));
      if (pts.empty() || (p - pts.back()).norm() > 1e-9) pts.push_back(p);
    }
    while (pts.size() > 1 && (pts.front() - pts.back()).norm() <= 1e-9) pts.pop_back();
    if (pts.size() < 3) continue;
    const double area = std::abs(SignedArea(pts));
    if (area > best_area) {
      best_area = area;
      contour = std::move(pts);
    }
  }
  if (contour.empty())
    throw InputError(source + ": the object is too thin to trace at blur sigma " + std::to_string(sigma));
  if (SignedArea(contour) < 0) std::reverse(contour.begin(), contour.end());
  // Start at the rightmost point (the lowest of equals), as the ellipse of
  // Example 1 starts at (a, 0).
  const auto start = std::min_element(contour.begin(), contour.end(), [](const auto& a, const auto& b) {
    return a.x() > b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::rotate(contour.begin(), start, contour.end());
  return contour;
}

}  // namespace

Silhouette TraceSilhouette(const GreyImage& image, const SilhouetteOptions& options, const std::string& source) {
  CheckSilhouetteOptions(options, source);
  const int w = image.width, h = image.height;
  if (w <= 0 || h <= 0 || image.pixels.size() != static_cast<size_t>(w) * h) {
    throw InputError(source + ": empty or inconsistent image");
  }
  // The background is the side that holds most of the border.
  const size_t npix = static_cast<size_t>(w) * h;
  const auto light = [&](size_t p) { return image.pixels[p] >= options.threshold; };
  long long border_total = 0, border_light = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!OnBorder(x, y, w, h)) continue;
      ++border_total;
      border_light += light(static_cast<size_t>(y) * w + x);
    }
  }
  const bool dark_object = (2 * border_light > border_total) != options.invert;
  const auto object_side = [&](size_t p) { return light(p) != dark_object; };
  const std::string side = dark_object ? "dark" : "light";
  const std::string seen = "the " + side + " object on a " + (dark_object ? "light" : "dark") + " background";
  // 8-connected components of the object side; keep the largest.
  Components comps = LabelComponents(object_side, w, h);
  const std::vector<int>& label = comps.label;
  const int components = comps.count, best = comps.best;
  const long long best_size = comps.best_size, object_pixels = comps.object_pixels;
  if (components == 0) {
    throw InputError(source + ": no " + side + " pixel (threshold " + std::to_string(options.threshold) +
                     ") inside a " + (dark_object ? "light" : "dark") + " border: the image holds no object" +
                     (options.invert ? "; drop --invert" : ""));
  }
  const BorderTouch touch = TouchOfBorder(label, best, w, h);
  const std::array<long long, 4>& contact = touch.side;
  const long long border_contact = touch.total;
  if (border_contact > 0 && !options.allow_border) {
    std::ostringstream m;
    m << source << ": " << seen << " (" << best_size << " pixels) touches the image border on " << border_contact
      << " pixels (top " << contact[0] << ", bottom " << contact[1] << ", left " << contact[2] << ", right "
      << contact[3] << "), so its outline there would be the image's edge; pad the image with background, pass "
      << (options.invert ? "no --invert" : "--invert") << " if the object is the " << (dark_object ? "light" : "dark")
      << " side, or --allow-border to trace it cut by the edge";
    throw InputError(m.str());
  }
  const std::vector<std::uint8_t> outside = OutsideOf(label, best, w, h);
  const int pw = w + 2;
  Silhouette result;
  result.components = components;
  for (int y = 1; y <= h; ++y) {
    for (int x = 1; x <= w; ++x) {
      const size_t p = static_cast<size_t>(y) * pw + x;
      if (outside[p]) continue;
      ++result.pixels;
      int open = 0;
      for (size_t q : {p - 1, p + 1, p - pw, p + pw}) open += outside[q];
      result.crack_edges += open;
      if (open > 0) ++result.boundary_pixels;
    }
  }
  result.holes_filled = result.pixels - best_size;
  result.other_pixels = object_pixels - best_size;
  result.dark_object = dark_object;
  result.border_contact = border_contact;
  if (static_cast<double>(result.pixels) > kMaxSilhouetteFill * static_cast<double>(npix)) {
    std::ostringstream m;
    m << source << ": " << seen << ", its holes filled, covers " << std::lround(100.0 * result.pixels / npix)
      << "% of the " << w << " x " << h << " image (more than " << std::lround(100 * kMaxSilhouetteFill)
      << "%): a frame or the background, not an object; crop the image to the object with a margin of background"
      << (options.invert ? ", or drop --invert" : ", or pass --invert if the object is the other side");
    throw InputError(m.str());
  }

  result.contour = TraceContour(outside, w, h, options.sigma, source);
  return result;
}

Object SilhouetteObject(const Silhouette& silhouette, const SilhouetteOptions& options, const std::string& name,
                        const std::string& source) {
  CheckSilhouetteOptions(options, source);
  if (static_cast<long long>(silhouette.contour.size()) < options.points) {
    std::ostringstream m;
    m << source << ": the traced boundary has " << silhouette.contour.size() << " points, fewer than the "
      << options.points << " requested";
    throw InputError(m.str());
  }
  return MakeObject(ResamplePolygon(silhouette.contour, options.points), std::nullopt, name);
}

Object ImportSilhouette(const std::string& png_path, const SilhouetteOptions& options) {
  return ImportSilhouetteTrace(png_path, options).object;
}

ImportedSilhouette ImportSilhouetteTrace(const std::string& png_path, const SilhouetteOptions& options) {
  // Options first, then the image is decoded and traced once.
  CheckSilhouetteOptions(options, png_path);
  ImportedSilhouette out;
  out.trace = TraceSilhouette(ReadPng(png_path), options, png_path);
  out.object = SilhouetteObject(out.trace, options, std::filesystem::path(png_path).stem().string(), png_path);
  return out;
}

std::string SilhouetteCsvComment(const ImportedSilhouette& imported, const SilhouetteOptions& options,
                                 const std::string& png_path) {
  const Silhouette& s = imported.trace;
  std::ostringstream comment;
  comment << "Imported from the silhouette " << std::filesystem::path(png_path).filename().string()
          << " by trigrasp import-silhouette --points " << options.points << " --threshold " << options.threshold
          << " --sigma " << options.sigma << (options.invert ? " --invert" : "")
          << (options.allow_border ? " --allow-border" : "") << ".\n"
          << (s.dark_object ? "Dark object on a light background; largest" : "Largest") << " 8-connected component ("
          << s.components << " found), holes filled (" << s.holes_filled << " pixels), " << s.pixels << " pixels;\n"
          << "outer boundary by marching squares at level 0.5 after a Gaussian blur, resampled uniformly by arc "
             "length.\n"
          << "Units are pixels, y flipped to grow upward. Normals estimated from the samples (perpendicular to the "
             "central-difference chord).";
  return comment.str();
}

std::string SilhouetteSummary(const ImportedSilhouette& imported) {
  const Silhouette& s = imported.trace;
  std::ostringstream line;
  line << imported.object.size() << " points from " << s.pixels << " pixels of the "
       << (s.dark_object ? "dark object on a light" : "light object on a dark") << " background";
  if (s.components > 1) {
    line << ", the largest of " << s.components << " shapes (the other " << s.components - 1 << ": " << s.other_pixels
         << " pixels in all)";
  }
  if (s.border_contact > 0) line << ", touching the border on " << s.border_contact << " pixels";
  line << ", area " << std::abs(SignedArea(imported.object.points)) << " px^2, perimeter "
       << Perimeter(imported.object.points) << " px";
  return line.str();
}

}  // namespace trigrasp
