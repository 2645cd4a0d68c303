#include "trigrasp/planner_report/fc_space_report.hpp"

#include "trigrasp/support/text.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

namespace trigrasp {
namespace {

double Share(std::int64_t part, std::int64_t whole) {
  return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

}  // namespace

std::string FormatFcSpaceReport(const FcSpace& space, const FcSpaceRequest& request) {
  std::ostringstream out;
  out << "trigrasp fcspace: " << request.label << " (" << request.source << "), N = " << space.n
      << " points, mu = " << space.mu << ", threads = " << request.threads << "\n";
  out << "  triples                      " << space.triples << "\n"
      << "  force-closure triples        " << space.fc_triples << " ("
      << Percent(Share(space.fc_triples, space.triples), 2) << ")\n"
      << "  pairs                        " << space.pairs << "\n"
      << "  pairs admitting a third      " << space.pairs_admitting << " ("
      << Percent(Share(space.pairs_admitting, space.pairs), 2) << ")\n"
      << "  time                         " << Fixed(space.seconds * 1e3, 3) << " ms\n";
  return out.str();
}

std::string FormatFcSpaceJson(const FcSpace& space, const FcSpaceRequest& request) {
  nlohmann::ordered_json j;
  j["object"] = request.label;
  j["source"] = request.source;
  j["points"] = space.n;
  j["mu"] = space.mu;
  j["threads"] = request.threads;
  j["triples"] = space.triples;
  j["fc_triples"] = space.fc_triples;
  j["fc_triple_share"] = Share(space.fc_triples, space.triples);
  j["pairs"] = space.pairs;
  j["pairs_admitting"] = space.pairs_admitting;
  j["pairs_admitting_share"] = Share(space.pairs_admitting, space.pairs);
  j["seconds"] = std::round(space.seconds * 1e9) / 1e9;
  return j.dump(2) + "\n";
}

}  // namespace trigrasp
