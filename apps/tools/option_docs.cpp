// docs/cli.md's options sections from the commands' option tables (core/option_table.hpp):
//   cablelash_option_docs COMMAND...         prints each command's section
//   cablelash_option_docs --write FILE       rewrites every section of FILE in place
// A section sits between "<!-- options: COMMAND -->" and "<!-- /options -->"; the test
// OptionTables.DocsMatchTheTables fails when the committed file and the tables differ.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "cablelash/io/output_set.hpp"
#include "option_docs.hpp"

int main(int argc, char** argv) {
  try {
    if (argc == 3 && std::string(argv[1]) == "--write") {
      std::ifstream in(argv[2]);
      std::stringstream text;
      text << in.rdbuf();
      if (!in) throw std::runtime_error(std::string("cannot read ") + argv[2]);
      cablelash::OutputSet out;  // the one writer (docs/output-set.md)
      out.add(argv[2], cablelash::cli::with_option_sections(text.str()));
      out.commit();
      return 0;
    }
    if (argc < 2) {
      std::cerr << "usage: cablelash_option_docs COMMAND... | --write FILE\n";
      return 2;
    }
    for (int i = 1; i < argc; ++i) std::cout << cablelash::cli::option_section(argv[i]);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cablelash_option_docs: " << e.what() << "\n";
    return 1;
  }
}
