#include "commands.hpp"
#include "options.hpp"

#include "trigrasp/planner/object.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

void trigrasp::cli::ExitInterrupted(const std::string& what) {
  const int signal = trigrasp::InterruptGuard::signal() > 0 ? trigrasp::InterruptGuard::signal() : SIGINT;
  std::fprintf(stderr, "trigrasp: interrupted: %s (%s)\n", what.c_str(),
               trigrasp::InterruptGuard::SignalName(signal).c_str());
  throw ExitStatus{128 + signal};
}

int main(int argc, char** argv) {
  // Everything inside the try, so that no exception ends the program without a message (the
  // construction of the commands throws too, were an option spelt twice).
  try {
    CLI::App app{"trigrasp: robust three-finger grasps of 2D objects, planned and proven in physics engines"};
    app.require_subcommand(1);
    // Every option's --help line shows its default (the value it holds before parsing).
    app.option_defaults()->always_capture_default();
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
      // Misspelt options first, before CLI11 reports a required option as
      // missing or an extra argument without naming the option.
      for (const CLI::App* cmd : app.get_subcommands([](CLI::App*) { return true; })) {
        if (argc >= 2 && cmd->get_name() == argv[1]) {
          trigrasp::cli::CheckOptionNames(*cmd, std::vector<std::string>(argv + 2, argv + argc));
        }
      }
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      // InputError escapes its own message; CLI11's and others' quote the
      // command line, which may hold any byte too.
      std::cerr << "trigrasp: " << trigrasp::EscapeNonPrintable(e.what()) << "\n";
      return 2;
    }
  } catch (const trigrasp::cli::ExitStatus& e) {
    return e.code;
  } catch (const trigrasp::IoError& e) {
    std::cerr << "trigrasp: " << trigrasp::EscapeNonPrintable(e.what()) << "\n";
    return trigrasp::kIoErrorExitStatus;
  } catch (const trigrasp::InputError& e) {
    std::cerr << "trigrasp: " << trigrasp::EscapeNonPrintable(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "trigrasp: internal error: " << trigrasp::EscapeNonPrintable(e.what()) << "\n";
    return 3;
  }
  return 0;
}
