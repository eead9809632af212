// Markdown to HTML through CommonMark: tables from pipe rows, text escaped by cmark,
// raw HTML dropped, images mapped to data URIs.
#include "cablelash/report/html.hpp"

#include <algorithm>

#include <gtest/gtest.h>

using namespace cablelash::report;

namespace {
/// The HTML without newlines (cmark puts blocks on lines of their own).
std::string flat(std::string html) {
  html.erase(std::remove(html.begin(), html.end(), '\n'), html.end());
  return html;
}
}  // namespace

TEST(Html, Base64MatchesRfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(Html, PipeTablesBecomeTablesWithCellsParsedAsMarkdown) {
  const std::string html = flat(markdown_to_html_body(
      "Intro *text*.\n\n| name | value |\n|---|---:|\n| `c_r` | 1.5 |\n| a \\| b | **2** |\n\nAfter.\n"));
  EXPECT_NE(html.find("<p>Intro <em>text</em>.</p>"), std::string::npos) << html;
  EXPECT_NE(html.find("<table>"), std::string::npos) << html;
  EXPECT_NE(html.find("<th class=\"num\"><p>value</p></th>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td><p><code>c_r</code></p></td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td class=\"num\"><p><strong>2</strong></p></td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<td><p>a | b</p></td>"), std::string::npos) << html;
  EXPECT_NE(html.find("<p>After.</p>"), std::string::npos);
}

TEST(Html, TextIsEscapedAndRawHtmlDropped) {
  const std::string html = markdown_to_html_body("A `<b>` & <script>alert(1)</script> x < y\n\n| h |\n|---|\n| <i>x</i> |\n");
  EXPECT_EQ(html.find("<script"), std::string::npos) << html;
  EXPECT_EQ(html.find("<i>"), std::string::npos) << html;
  EXPECT_NE(html.find("<code>&lt;b&gt;</code>"), std::string::npos) << html;
  EXPECT_NE(html.find("&amp;"), std::string::npos);
  EXPECT_NE(html.find("x &lt; y"), std::string::npos);
}

TEST(Html, TablesInsideCodeBlocksStayCode) {
  const std::string html = markdown_to_html_body("```\n| a |\n|---|\n```\n");
  EXPECT_EQ(html.find("<table>"), std::string::npos) << html;
  EXPECT_NE(html.find("<pre><code>| a |"), std::string::npos) << html;
}

TEST(Html, PagesAreStandaloneAndImagesCanBeInlined) {
  const std::string md = "# Title\n\n![a figure](fig.png)\n";
  const std::string page = markdown_to_html_page(md, "report <1>");
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(page.find("<title>report &lt;1&gt;</title>"), std::string::npos) << page.substr(0, 300);
  EXPECT_NE(page.find("<style>"), std::string::npos);
  EXPECT_EQ(page.find("http://"), std::string::npos);  // no network resources
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_NE(page.find("<img src=\"fig.png\" alt=\"a figure\" />"), std::string::npos) << page;
  const std::string inlined = markdown_to_html_page(md, "r", [](const std::string& url) -> std::optional<std::string> {
    if (url == "fig.png") return "data:image/png;base64,iVBORw0K";
    return std::nullopt;
  });
  EXPECT_NE(inlined.find("<img src=\"data:image/png;base64,iVBORw0K\""), std::string::npos) << inlined;
}
