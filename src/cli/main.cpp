#include <iostream>

#include "prsls/cli/commands.hpp"

int main(int argc, char** argv) {
  return prsls::cli::runCommandLine(std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
}
