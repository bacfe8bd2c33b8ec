// A self-contained HTML page built from sections, tables, preformatted text and images
// embedded as data URIs (no external files, no scripts, no server).
#pragma once

#include <string>
#include <vector>

namespace panto::render {

/// Escapes &, <, >, " and '.
std::string html_escape(const std::string& text);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  /// `row_class[k]` (optional) is a CSS class for row k: "pass", "fail" or "highlight".
  /// Cells are escaped; a cell "PASS"/"FAIL" is coloured.
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
             const std::vector<std::string>& row_class = {});
  void preformatted(const std::string& text, const std::string& summary);
  void image(const std::string& data_uri, const std::string& caption);
  std::string html() const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace panto::render
