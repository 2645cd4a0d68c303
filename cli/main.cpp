#include "commands.hpp"

#include "trigrasp/planner/object.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

namespace {

// Every message reaches stderr through here, and many quote input text (a
// CSV header, a PNG chunk type, a file name): bytes outside printable ASCII
// become \xNN so a message is always one printable line.
std::string Printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", byte);
      out += hex;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"trigrasp: robust three-finger grasps of 2D objects, planned and proven in physics engines"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "trigrasp 0.1.0");
  trigrasp::cli::RegisterDemo(app);
  trigrasp::cli::RegisterPlan(app);
  trigrasp::cli::RegisterFcSpace(app);
  trigrasp::cli::RegisterScaling(app);
  trigrasp::cli::RegisterSimulate(app);
  trigrasp::cli::RegisterValidate(app);
  trigrasp::cli::RegisterJudge(app);
  trigrasp::cli::RegisterCrossEngine(app);
  trigrasp::cli::RegisterExperiment(app);
  trigrasp::cli::RegisterTable(app);
  trigrasp::cli::RegisterMerge(app);
  trigrasp::cli::RegisterGenerateObjects(app);
  trigrasp::cli::RegisterImportSilhouette(app);
  trigrasp::cli::RegisterQuality(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "trigrasp: " << Printable(e.what()) << "\n";
    return 2;
  } catch (const trigrasp::cli::ExitStatus& e) {
    return e.code;
  } catch (const trigrasp::InputError& e) {
    std::cerr << "trigrasp: " << Printable(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trigrasp: internal error: " << Printable(e.what()) << "\n";
    return 3;
  }
  return 0;
}
