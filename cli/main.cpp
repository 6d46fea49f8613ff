// The gannet program: the command line of cli/cli.hpp with gannet's own target types.

#include "cli/cli.hpp"

int main(int argc, char** argv) {
  return gannet::cli::main(argc, argv);
}
