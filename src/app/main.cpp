// mpcue command-line entry point.
#include "cli.hpp"

int main(int argc, char** argv) { return mpcue::run_cli(argc, argv); }
