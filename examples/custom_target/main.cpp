// gannet_spring: gannet's command line with the target type "spring_plate" added.

#include "cli/cli.hpp"
#include "spring_plate.hpp"

int main(int argc, char** argv) {
  spring::register_spring_plate();
  return gannet::cli::main(argc, argv);
}
