// html_report.h -- the demo's index.html: every figure with a caption, one file to open.
#pragma once

#include <string>
#include <vector>

namespace lakecast {

/// How the report shows a file, by its extension: .png/.jpg/.gif/.webp/.svg as an image,
/// .mp4/.webm/.ogv as a video player, anything else (JSON, CSV, ...) as a link.
enum class ReportMedia { Image, Video, Link };
ReportMedia reportMediaKind(const std::string &file);

struct ReportFigure {
    std::string file;     // path relative to the report folder (image, video or other file)
    std::string caption;  // plain text (escaped when written)
    bool wide = false;    // spans the page width (montages)
};

struct ReportSection {
    std::string title;
    std::string text;  // plain text paragraph (escaped)
    std::vector<ReportFigure> figures;
    std::string preformatted;  // optional <pre> block (e.g. metrics.json), escaped
};

/// Writes a self-contained HTML page (no scripts, no external resources) to `path`
/// through a temporary file. Throws lakecast::Error if it cannot be written.
void writeHtmlReport(const std::string &path, const std::string &title, const std::string &intro,
                     const std::vector<ReportSection> &sections);

std::string htmlEscape(const std::string &text);

}  // namespace lakecast
