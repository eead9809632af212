// Uses the installed report module: Markdown with a table to HTML.
#include <cstdio>
#include <string>

#include <cablelash/report/html.hpp>

int main() {
  const std::string html = cablelash::report::markdown_to_html_body("| a |\n|---|\n| 1 |\n");
  if (html.find("<table>") == std::string::npos) {
    std::puts("downstream_report: no table");
    return 1;
  }
  std::puts("downstream_report: ok");
  return 0;
}
