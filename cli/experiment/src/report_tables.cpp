#include "report_parts.hpp"

#include "trigrasp/support/text.hpp"

#include <sstream>
#include <string>

// The report's text: rates, LaTeX escapes and the LaTeX float (Markdown
// tables are trigrasp::TextTable's).
namespace trigrasp::experiment::report_parts {

std::string RateText(const SummaryRow& r, bool latex) {
  if (r.valid == 0) return r.no_grasp > 0 ? "n/a (no grasp)" : "n/a";
  if (latex) {
    return "\\begin{tabular}[t]{@{}c@{}}$" + Printf("%.2f", r.rate) + "$\\\\[-2pt]{\\tiny[" + Printf("%.2f", r.ci_low) +
           ", " + Printf("%.2f", r.ci_high) + "]}" +
           (r.valid < r.trials ? "\\\\[-3pt]{\\tiny $n=" + std::to_string(r.valid) + "$}" : "") + "\\end{tabular}";
  }
  return Printf("%.2f", r.rate) + " [" + Printf("%.2f", r.ci_low) + ", " + Printf("%.2f", r.ci_high) + "] (" +
         std::to_string(r.held) + "/" + std::to_string(r.valid) + ")";
}

std::string Latex(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '_' || c == '&' || c == '%' || c == '#') o += '\\';
    o += c;
  }
  return o;
}

std::string Render(const LatexFloat& t, int ncols) {
  std::ostringstream o;
  o << "% Needs \\usepackage{booktabs}.\n\\begin{table*}[t]\n\\centering\n\\caption{" << t.caption << "}\n\\label{"
    << t.label << "}\n\\scriptsize\n\\setlength{\\tabcolsep}{2.5pt}\n\\begin{tabular}{" << t.columns
    << "}\n\\toprule\n";
  for (const auto& h : t.head) o << h << "\n";
  for (const auto& group : t.groups) {
    o << "\\midrule\n\\multicolumn{" << ncols << "}{@{}l}{" << group.title << "} \\\\\n";
    for (const auto& r : group.rows) {
      for (size_t i = 0; i < r.size(); ++i) o << (i ? " & " : "") << r[i];
      o << " \\\\\n";
    }
  }
  o << "\\bottomrule\n\\end{tabular}\n";
  for (const auto& n : t.notes) o << "\n\\smallskip\n{\\footnotesize\\raggedright " << n << "\\par}\n";
  o << "\\end{table*}\n";
  return o.str();
}

std::string SecondsText(double s) { return s < 1.0 ? Printf("%.3g", 1e3 * s) + " ms" : Printf("%.3g", s) + " s"; }

}  // namespace trigrasp::experiment::report_parts
