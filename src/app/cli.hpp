#pragma once
// The `mpcue` command line: run, scenarios, platforms, config.

namespace mpcue {

/// Parses the arguments and runs the command. Returns the process exit code; never throws.
/// Exit codes: 0 done; 1 an error in a file, a setting or while running ("mpcue: error: ...");
/// 2 a command-line usage error (one line "mpcue: error: ..."); 3 a command left the platform
/// limits.
int run_cli(int argc, char** argv);

}  // namespace mpcue
