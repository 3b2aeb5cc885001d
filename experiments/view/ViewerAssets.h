// The page of `btit view` (page.html, page.js, page.css in this folder), compiled into btit so
// that the tool needs no file beside it, in the build tree and installed alike.
#pragma once

#include <string_view>

namespace btit::cli::view {

/// page.html: the template, with @TITLE@, @CSS@, @JS@ and @DATA@ to fill in.
extern const std::string_view kPageHtml;
/// page.js: the replay.
extern const std::string_view kPageJs;
/// page.css: the style.
extern const std::string_view kPageCss;

}  // namespace btit::cli::view
