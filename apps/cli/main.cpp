// lyapkit: transient stability of grid-following converters (see README.md, SPEC §7).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/cli/common.h"
#include "lib/error.h"
#include "lib/version.h"

int main(int argc, char** argv) {
  CLI::App app{
      fmt::format("lyapkit {} — stability domains, Lyapunov functions and PLL-reset "
                  "triggers for grid-following converters",
                  lyapkit::kVersion)};
  app.set_version_flag("--version", lyapkit::kVersion);
  app.require_subcommand(0, 1);
  lyapkit::cli::register_model(app);
  lyapkit::cli::register_models(app);
  lyapkit::cli::register_sd(app);
  lyapkit::cli::register_cct(app);
  lyapkit::cli::register_zubov(app);
  lyapkit::cli::register_ablm(app);
  lyapkit::cli::register_atrm(app);
  lyapkit::cli::register_codegen(app);
  lyapkit::cli::register_certify(app);
  lyapkit::cli::register_simulate(app);
  lyapkit::cli::register_network(app);
  lyapkit::cli::register_sweep(app);
  lyapkit::cli::register_sweep_merge(app);
  lyapkit::cli::register_sweep_report(app);
  lyapkit::cli::register_serve(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      const auto extra = app.remaining();
      std::string names;
      for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; }))
        names += (names.empty() ? "" : " ") + command->get_name();
      std::cerr << "lyapkit: "
                << (extra.empty() ? std::string("a command is required")
                                  : "unknown command '" + extra.front() + "'")
                << " (commands: " << names << "; see lyapkit --help)\n";
      return 2;
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lyapkit: " << e.what() << " (see lyapkit --help)\n";
    return 2;
  } catch (const lyapkit::cli::ExitCode& e) {
    return e.code;
  } catch (const lyapkit::Error& e) {
    std::cerr << "lyapkit: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lyapkit: unexpected error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
