// rvmedial: medial axis partitioning of right ventricles. See README.md.
#include <iostream>

#include "cli/common.hpp"
#include "cli/messages.hpp"
#include "core/allocator.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

int main(int argc, char** argv) {
  using namespace rvmedial;
  cli::claim_stderr();
  keep_freed_memory();
  huge_pages_for_heap();
  // Library diagnostics become exceptions with messages of our own; no VTK pop-up output.
  io::silence_itk_output();
  io::silence_vtk_output();
  CLI::App app{
      "rvmedial " RVMEDIAL_VERSION
      ": medial axis of segmented right ventricles, partitioned and tracked over the heartbeat"};
  app.set_version_flag("--version", RVMEDIAL_VERSION);
  app.require_subcommand(1);
  int exit_code = cli::kOk;
  cli::register_info(app, exit_code);
  cli::register_surface(app, exit_code);
  cli::register_phantom(app, exit_code);
  cli::register_run(app, exit_code);
  cli::register_report(app, exit_code);
  cli::register_cohort(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, std::cout, cli::user_err());
    return code == 0 ? cli::kOk : cli::kUsageError;
  } catch (const InputError& e) {
    cli::user_err() << "rvmedial: error: " << e.what() << '\n';
    return cli::kInputError;
  } catch (const ParameterError& e) {
    cli::user_err() << "rvmedial: error: " << e.what() << '\n';
    return cli::kUsageError;
  } catch (const OutputError& e) {
    cli::user_err() << "rvmedial: error: " << e.what() << '\n';
    return cli::kOutputError;
  } catch (const std::exception& e) {
    cli::user_err() << "rvmedial: internal error: " << e.what()
                    << " (please report this with the input)\n";
    return cli::kInternalError;
  }
  return exit_code;
}
