#include "trigrasp/planner/object_io.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string_view>

namespace trigrasp {
namespace {

// Trims spaces, tabs and carriage returns from both ends.
std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Splits on commas into trimmed fields; a trailing comma gives an empty last
// field. Reuses @p out to keep the per-line cost to the scan itself.
void SplitCommas(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(Trim(line.substr(start)));
      return;
    }
    out.push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  std::ostringstream m;
  m << source << ":" << line << ": " << what;
  throw InputError(m.str());
}

double ParseNumber(std::string_view field, const std::string& source, int line, const char* column) {
  double v = 0.0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec == std::errc::result_out_of_range && ptr == end) {
    Fail(source, line, std::string(column) + " value '" + std::string(field) + "' is out of range");
  }
  if (field.empty() || ec != std::errc() || ptr != end) {
    Fail(source, line, std::string("cannot parse ") + column + " value '" + std::string(field) + "'");
  }
  if (!std::isfinite(v)) Fail(source, line, std::string(column) + " value '" + std::string(field) + "' is not finite");
  return v;
}

}  // namespace

Object ParseObjectCsv(const std::string& text, const std::string& source) {
  int line_no = 0;
  int columns = 0;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> theta;
  std::vector<int> point_lines;
  std::vector<std::string_view> fields;
  const std::string_view all(text);
  size_t pos = 0;
  while (pos < all.size()) {
    size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    const std::string_view line = Trim(all.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    SplitCommas(line, fields);
    if (columns == 0) {
      if (fields.size() == 2 && fields[0] == "x" && fields[1] == "y") {
        columns = 2;
      } else if (fields.size() == 3 && fields[0] == "x" && fields[1] == "y" && fields[2] == "theta") {
        columns = 3;
      } else {
        Fail(source, line_no, "expected a header 'x,y' or 'x,y,theta', found '" + std::string(line) + "'");
      }
      continue;
    }
    if (static_cast<int>(fields.size()) != columns) {
      std::ostringstream m;
      m << "expected " << columns << " fields, found " << fields.size() << " in '" << line << "'";
      Fail(source, line_no, m.str());
    }
    if (points.size() == static_cast<size_t>(kMaxObjectPoints)) {
      Fail(source, line_no, "more than " + std::to_string(kMaxObjectPoints) + " points (the bound on object size)");
    }
    const double x = ParseNumber(fields[0], source, line_no, "x");
    const double y = ParseNumber(fields[1], source, line_no, "y");
    points.emplace_back(x, y);
    point_lines.push_back(line_no);
    if (columns == 3) theta.push_back(ParseNumber(fields[2], source, line_no, "theta"));
  }
  if (columns == 0) throw InputError(source + ": no header 'x,y' or 'x,y,theta' found");
  const int n = static_cast<int>(points.size());
  // Name the line of a repeated point here, where lines are known.
  for (int i = 0; i < n && n >= 2; ++i) {
    const int k = (i + 1) % n;
    if (points[static_cast<size_t>(i)] == points[static_cast<size_t>(k)]) {
      std::ostringstream m;
      m << "point " << k + 1 << " repeats point " << i + 1 << " (" << points[static_cast<size_t>(k)].x() << ", "
        << points[static_cast<size_t>(k)].y() << ")";
      Fail(source, point_lines[static_cast<size_t>(k)], m.str());
    }
  }
  std::optional<std::vector<double>> maybe_theta;
  if (columns == 3) maybe_theta = std::move(theta);
  return MakeObject(std::move(points), std::move(maybe_theta), source);
}

Object ReadObjectCsv(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not an object file");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path + ": cannot open object file (" + std::string(std::strerror(errno)) + ")");
  }
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size > kMaxObjectFileBytes) {
    throw InputError(path + ": file of " + std::to_string(size) + " bytes is over the bound of " +
                     std::to_string(kMaxObjectFileBytes) + " for an object file");
  }
  if (size > 0) {
    text.resize(static_cast<size_t>(size));
    in.seekg(0, std::ios::beg);
    in.read(text.data(), size);
  }
  if (in.bad() || (size > 0 && in.gcount() != size)) throw InputError(path + ": read error");
  if (text.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    throw InputError(path +
                     ": is a PNG image, not an object CSV; plan, validate, simulate and fcspace take a .png --object "
                     "directly (--points N, default 200), and `trigrasp import-silhouette --png " +
                     path + " --out OBJECT.csv` writes it as a CSV");
  }
  return ParseObjectCsv(text, path);
}

std::string FormatObjectCsv(const Object& object, const std::string& comment) {
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string l;
    while (std::getline(lines, l)) out << "# " << l << "\n";
  }
  out << "x,y,theta\n" << std::setprecision(17);
  for (int i = 0; i < object.size(); ++i) {
    out << object.points[static_cast<size_t>(i)].x() << "," << object.points[static_cast<size_t>(i)].y() << ","
        << object.theta[static_cast<size_t>(i)] << "\n";
  }
  return out.str();
}

std::string ObjectFileLabel(const std::string& path) {
  const std::string stem = std::filesystem::path(path).stem().string();
  return stem.empty() ? path : stem;
}

Object ReadNamedObjectCsv(const std::string& path) {
  Object o = ReadObjectCsv(path);
  o.name = ObjectFileLabel(path);
  return o;
}

}  // namespace trigrasp
