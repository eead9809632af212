#pragma once
// The report's HTML, rendered from its Markdown by CommonMark (libcmark): every text is
// escaped by cmark, raw HTML in the Markdown is dropped (cmark's safe default), and the
// page carries its own small stylesheet, so it opens from disk with no network.
//
// cmark is plain CommonMark, which has no tables; GitHub-style pipe tables (a line of
// `| a | b |`, a delimiter line `|---|--:|`, rows) are turned into table blocks whose
// cells are parsed by cmark like any other Markdown, so report.md reads the same on
// GitHub and in the browser.
#include <functional>
#include <optional>
#include <string>

namespace cablelash::report {

/// Rewrites an image's URL (to a data URI, say); nullopt keeps it.
using ImageUrlMap = std::function<std::optional<std::string>(const std::string& url)>;

/// The HTML body (no <html> wrapper) for `markdown`.
[[nodiscard]] std::string markdown_to_html_body(const std::string& markdown, const ImageUrlMap& images = {});

/// A whole page: doctype, UTF-8, the title, the embedded stylesheet, the body.
[[nodiscard]] std::string markdown_to_html_page(const std::string& markdown, const std::string& title,
                                                const ImageUrlMap& images = {});

/// RFC 4648 base64 of `bytes` (for data URIs).
[[nodiscard]] std::string base64(std::string_view bytes);

}  // namespace cablelash::report
