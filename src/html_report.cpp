#include "src/html_report.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

namespace lakecast {

std::string htmlEscape(const std::string &text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

ReportMedia reportMediaKind(const std::string &file) {
    std::string ext = std::filesystem::path(file).extension().string();
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".gif" || ext == ".webp" ||
        ext == ".svg")
        return ReportMedia::Image;
    if (ext == ".mp4" || ext == ".webm" || ext == ".ogv") return ReportMedia::Video;
    return ReportMedia::Link;
}

void writeHtmlReport(const std::string &path, const std::string &title, const std::string &intro,
                     const std::vector<ReportSection> &sections) {
    std::ostringstream html;
    html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
         << htmlEscape(title) << "</title>\n<style>\n"
         << "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1400px;margin:2em "
            "auto;"
            "padding:0 1em;color:#222;background:#fafafa;line-height:1.45}\n"
         << "h1{font-size:1.6em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc}\n"
         << ".figs{display:flex;flex-wrap:wrap;gap:1em}\n"
         << "figure{margin:0;flex:1 1 380px;background:#fff;border:1px solid #ddd;padding:.5em}\n"
         << "figure.wide{flex-basis:100%}\nfigure img,figure "
            "video{width:100%;height:auto;display:block}\n"
         << "figcaption{font-size:.9em;color:#444;margin-top:.4em}\n"
         << "pre{background:#fff;border:1px solid "
            "#ddd;padding:.8em;overflow-x:auto;font-size:.85em}\n"
         << "</style>\n</head>\n<body>\n<h1>" << htmlEscape(title) << "</h1>\n<p>"
         << htmlEscape(intro) << "</p>\n";
    for (const auto &s : sections) {
        html << "<h2>" << htmlEscape(s.title) << "</h2>\n";
        if (!s.text.empty()) html << "<p>" << htmlEscape(s.text) << "</p>\n";
        if (!s.figures.empty()) {
            html << "<div class=\"figs\">\n";
            for (const auto &f : s.figures) {
                const std::string file = htmlEscape(f.file), caption = htmlEscape(f.caption);
                html << "<figure" << (f.wide ? " class=\"wide\"" : "") << ">";
                switch (reportMediaKind(f.file)) {
                    case ReportMedia::Image:
                        html << "<a href=\"" << file << "\"><img src=\"" << file << "\" alt=\""
                             << caption << "\"></a>";
                        break;
                    case ReportMedia::Video:
                        html << "<video controls loop muted playsinline src=\"" << file
                             << "\"></video>";
                        break;
                    case ReportMedia::Link:
                        html << "<a href=\"" << file << "\">" << file << "</a>";
                        break;
                }
                html << "<figcaption>" << caption << "</figcaption></figure>\n";
            }
            html << "</div>\n";
        }
        if (!s.preformatted.empty()) html << "<pre>" << htmlEscape(s.preformatted) << "</pre>\n";
    }
    html << "</body>\n</html>\n";

    writeFileAtomically(path, html.str());
}

}  // namespace lakecast
