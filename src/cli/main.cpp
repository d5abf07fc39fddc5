// qscope: git-style dispatcher. Exit codes: 0 ok, 1 runtime failure, 2 bad input.
#include <cstdio>
#include <exception>

#include "cli/command.h"
#include "core/version.h"
#include "store/atomic_file.h"

int main(int argc, char** argv) {
  CLI::App app{
      "qscope: reproduce and explore \"Is Q-learning an Ill-posed Problem?\" (ESANN 2025)"};
  app.set_version_flag("--version", qscope::kVersion);
  app.require_subcommand(1);
  app.fallthrough();
  qscope::cli::AddRegisteredCommands(app);
  const char* sub = argc > 1 ? argv[1] : "";
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "qscope %s: %s\n", sub, e.what());
    return 2;
  } catch (const qscope::cli::UsageError& e) {
    std::fprintf(stderr, "qscope %s: %s\n", sub, e.what());
    return 2;
  } catch (const qscope::StoreError& e) {
    std::fprintf(stderr, "qscope %s: %s\n", sub, e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qscope %s: error: %s\n", sub, e.what());
    return 1;
  }
  return 0;
}
