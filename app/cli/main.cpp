#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  maxq::cli::Args args(argv + 1, argv + argc);
  return maxq::cli::runCli(args, std::cout, std::cerr);
}
