#include "render/report.h"

namespace panto::render {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::heading(const std::string& text, int level) {
  const char digit = static_cast<char>('0' + (level < 1 ? 1 : level > 4 ? 4 : level));
  const std::string h{'h', digit};
  body_ += "<" + h + ">" + html_escape(text) + "</" + h + ">\n";
}

void HtmlReport::paragraph(const std::string& text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }

void HtmlReport::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                       const std::vector<std::string>& row_class) {
  body_ += "<div class=\"scroll\"><table>\n<tr>";
  for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const std::string cls = r < row_class.size() && !row_class[r].empty() ? " class=\"" + row_class[r] + "\"" : "";
    body_ += "<tr" + cls + ">";
    for (const auto& cell : rows[r]) {
      if (cell == "PASS" || cell == "FAIL")
        body_ += "<td class=\"" + std::string(cell == "PASS" ? "pass" : "fail") + "\">" + cell + "</td>";
      else
        body_ += "<td>" + html_escape(cell) + "</td>";
    }
    body_ += "</tr>\n";
  }
  body_ += "</table></div>\n";
}

void HtmlReport::preformatted(const std::string& text, const std::string& summary) {
  body_ += "<details open><summary>" + html_escape(summary) + "</summary><pre>" + html_escape(text) +
           "</pre></details>\n";
}

void HtmlReport::image(const std::string& data_uri, const std::string& caption) {
  body_ += "<figure><img src=\"" + data_uri + "\" alt=\"" + html_escape(caption) + "\"><figcaption>" +
           html_escape(caption) + "</figcaption></figure>\n";
}

std::string HtmlReport::html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + html_escape(title_) +
         "</title>\n<style>\n"
         "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;"
         "color:#222;line-height:1.4}\n"
         "h1{font-size:1.6em;border-bottom:2px solid #345;padding-bottom:.2em}h2{font-size:1.3em;margin-top:1.6em;"
         "color:#234}\n"
         "table{border-collapse:collapse;margin:.6em 0;font-size:.92em}th,td{border:1px solid #bbb;padding:.25em .6em;"
         "text-align:right}th{background:#e8edf2}td:first-child,th:first-child{text-align:left}\n"
         "td.pass{background:#d6f5d6;color:#105010;font-weight:bold}td.fail{background:#f8d4d4;color:#801010;"
         "font-weight:bold}tr.highlight td{background:#fff3c4}\n"
         ".scroll{overflow-x:auto}figure{margin:1.2em 0}img{width:100%;height:auto;border:1px solid #ddd}"
         "figcaption{font-size:.9em;color:#555}\n"
         "pre{background:#f5f5f5;padding:.8em;overflow-x:auto;font-size:.85em}summary{cursor:pointer;font-weight:bold}\n"
         "</style>\n</head>\n<body>\n<h1>" +
         html_escape(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

}  // namespace panto::render
