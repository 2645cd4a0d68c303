#include "trigrasp/experiment/demo.hpp"

#include "trigrasp/planner/generators.hpp"
#include "trigrasp/planner/object_io.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include <sstream>
#include <stdexcept>
#include <system_error>

namespace trigrasp::experiment {

std::string WithoutSilhouetteObjects(const std::string& toml) {
  std::istringstream in(toml);
  std::string out, block, line;
  bool object = false;
  auto flush = [&] {
    if (!(object && block.find(".png\"") != std::string::npos)) out += block;
    block.clear();
  };
  while (std::getline(in, line)) {
    if (line.rfind("[[objects]]", 0) == 0 || (line.rfind('[', 0) == 0 && line.rfind("[[objects.", 0) != 0)) {
      flush();
      object = line.rfind("[[objects]]", 0) == 0;
    }
    block += line + "\n";
  }
  flush();
  return out;
}

ExperimentSpec MakeDemoSpec(const std::string& paper_toml, const std::filesystem::path& scratch, int trials,
                            std::uint64_t seed, const std::vector<std::string>& engines) {
  for (const ScenarioObject& s : MakeScenarioObjects()) {
    WriteFileAtomic((scratch / "objects" / s.file).string(), FormatObjectCsv(s.object, s.comment));
  }
  ExperimentSpec spec =
      ParseSpec(WithoutSilhouetteObjects(paper_toml), "paper.toml (built in)", (scratch / "experiments").string());
  spec.name = "demo";
  spec.trials = trials;
  spec.seed = seed;
  spec.engines = engines;
  std::erase_if(spec.methods, [](const Arm& arm) { return arm.planner.empty(); });
  spec.position_error = {0.0, spec.plot_error};
  spec.magnitude = {spec.plot_magnitude};
  return spec;
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

std::string DemoTables(const Report& report) {
  const auto file = [&report](const std::string& name) -> const std::string& {
    for (const auto& [path, text] : report.files)
      if (path == name) return text;
    throw std::invalid_argument("DemoTables: the report has no " + name);
  };
  return file("table1.md") + "\n" + file("table2.md");
}

}  // namespace trigrasp::experiment
