// The loopdyn command-line tool (its commands and error handling: tools/cli_main.cpp).

#include "cli_main.hpp"

int main(int argc, char** argv) { return loopdyn::cli::run_cli(argc, argv); }
