// test_vector_figures.cpp -- histogram, colour band and stand-alone colour bar as SVG and
// PDF (Cairo) through the real binary: the files parse and hold what they should.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/figures_cairo.h"
#include "tests/io/nc_fixture.h"
#include "tests/support/cli.h"

namespace {

using lakecast::test::runLakecast;
using lakecast::test::TempDir;

const std::string kDemo = LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc";

std::string slurp(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::size_t count(const std::string &s, const std::string &needle) {
    std::size_t n = 0;
    for (std::size_t p = s.find(needle); p != std::string::npos; p = s.find(needle, p + 1)) ++n;
    return n;
}

/// The stop-color of every gradient stop, in order.
std::vector<std::string> stopColours(const std::string &svg) {
    std::vector<std::string> out;
    const std::string key = "stop-color:";
    for (std::size_t p = svg.find("<stop "); p != std::string::npos;
         p = svg.find("<stop ", p + 1)) {
        const auto c = svg.find(key, p), e = svg.find(';', c);
        if (c == std::string::npos || e == std::string::npos) break;
        out.push_back(svg.substr(c + key.size(), e - c - key.size()));
    }
    return out;
}

/// A small XML well-formedness check: every element closed in order, one root element,
/// quotes balanced inside tags; the root's name. Throws a message on the first fault.
std::string xmlRoot(const std::string &x) {
    std::vector<std::string> open;
    std::string root;
    int roots = 0;
    std::size_t i = 0;
    while ((i = x.find('<', i)) != std::string::npos) {
        if (x.compare(i, 4, "<!--") == 0) {
            const auto e = x.find("-->", i);
            if (e == std::string::npos) throw std::runtime_error("unclosed comment");
            i = e + 3;
            continue;
        }
        if (x.compare(i, 2, "<?") == 0 || x.compare(i, 2, "<!") == 0) {
            i = x.find('>', i);
            if (i == std::string::npos) throw std::runtime_error("unclosed declaration");
            continue;
        }
        std::size_t j = i + 1;
        char quote = 0;
        for (; j < x.size(); ++j) {
            if (quote) {
                if (x[j] == quote) quote = 0;
            } else if (x[j] == '"' || x[j] == '\'') {
                quote = x[j];
            } else if (x[j] == '>') {
                break;
            }
        }
        if (j >= x.size()) throw std::runtime_error("unclosed tag at " + std::to_string(i));
        const std::string tag = x.substr(i + 1, j - i - 1);
        if (tag.empty()) throw std::runtime_error("empty tag");
        if (tag[0] == '/') {
            const std::string name = tag.substr(1, tag.find_first_of(" \t\n", 1) - 1);
            if (open.empty() || open.back() != name)
                throw std::runtime_error("</" + name + "> closes " +
                                         (open.empty() ? std::string("nothing") : open.back()));
            open.pop_back();
        } else {
            const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
            if (open.empty()) {
                ++roots;
                root = name;
            }
            if (tag.back() != '/') open.push_back(name);
        }
        i = j + 1;
    }
    if (!open.empty()) throw std::runtime_error("<" + open.back() + "> is never closed");
    if (roots != 1) throw std::runtime_error(std::to_string(roots) + " root elements");
    return root;
}

/// Pages of a PDF ("/Type /Page" objects, not "/Type /Pages").
std::size_t pdfPages(const std::string &pdf) {
    return count(pdf, "/Type /Page") - count(pdf, "/Type /Pages");
}

}  // namespace

TEST_CASE("the XML check finds what is not well-formed", "[vector]") {
    CHECK(xmlRoot("<?xml version=\"1.0\"?><svg a=\"x>y\"><g><path/></g></svg>") == "svg");
    CHECK_THROWS(xmlRoot("<svg><g></svg>"));
    CHECK_THROWS(xmlRoot("<svg></svg><svg></svg>"));
    CHECK_THROWS(xmlRoot("<svg><path"));
    CHECK(lakecast::isVectorFigurePath("a/b.SVG"));
    CHECK(lakecast::isVectorFigurePath("b.pdf"));
    CHECK_FALSE(lakecast::isVectorFigurePath("b.png"));
}

TEST_CASE("histogram, tf and --colour-bar write SVG and PDF by extension", "[vector][cli]") {
    REQUIRE(std::filesystem::exists(kDemo));
    TempDir dir("vector_figures");
    const auto h = runLakecast("histogram " + kDemo + " -q --bins 7 -o " + dir.file("h.svg"));
    INFO(h.out);
    REQUIRE(h.status == 0);
    const std::string svg = slurp(dir.file("h.svg"));
    REQUIRE_NOTHROW(xmlRoot(svg));
    CHECK(xmlRoot(svg) == "svg");
    CHECK(svg.find("width=\"1000pt\" height=\"620pt\"") != std::string::npos);
    // white page, 7 bars, the grid lines and text as glyphs
    CHECK(count(svg, "fill:rgb(") >= 8);
    CHECK(count(svg, "<use xlink:href=\"#glyph") > 50);

    const auto hp = runLakecast("histogram " + kDemo + " -q -o " + dir.file("h.pdf"));
    REQUIRE(hp.status == 0);
    const std::string pdf = slurp(dir.file("h.pdf"));
    CHECK(pdf.rfind("%PDF-", 0) == 0);
    CHECK(pdfPages(pdf) == 1);
    CHECK(pdf.find("%%EOF") != std::string::npos);

    const auto t = runLakecast("tf " + kDemo + " -q --levels 64 -o " + dir.file("band.svg") +
                               " --colour-bar " + dir.file("bar.pdf"));
    INFO(t.out);
    REQUIRE(t.status == 0);
    const std::string band = slurp(dir.file("band.svg"));
    CHECK(xmlRoot(band) == "svg");
    // The band is one shape filled with one gradient (no seams between 64 abutting
    // rectangles): a hard step at each level edge, two stops there, the levels' colours
    CHECK(count(band, "<linearGradient") == 1);
    CHECK(count(band, "<stop ") == 2 * 64);
    CHECK(count(band, "fill:url(#linear") == 1);
    CHECK(count(band, "fill:rgb(") < 64);
    const std::vector<std::string> stops = stopColours(band);
    REQUIRE(stops.size() == 128u);
    for (std::size_t q = 0; q < 64; ++q) CHECK(stops[2 * q] == stops[2 * q + 1]);
    CHECK(stops[0] != stops[127]);
    std::set<std::string> distinct(stops.begin(), stops.end());
    CHECK(distinct.size() >= 32);
    const std::string bar = slurp(dir.file("bar.pdf"));
    CHECK(bar.rfind("%PDF-", 0) == 0);
    CHECK(pdfPages(bar) == 1);

    const auto b = runLakecast("tf " + kDemo + " -q -o " + dir.file("band.pdf") + " --colour-bar " +
                               dir.file("bar.svg") + " --colour-bar-horizontal");
    REQUIRE(b.status == 0);
    const std::string hbar = slurp(dir.file("bar.svg"));
    CHECK(xmlRoot(hbar) == "svg");
    CHECK(count(hbar, "<linearGradient") == 1);  // the colour bar: one gradient too
    CHECK(count(hbar, "<stop ") == 2 * 256);
    CHECK(pdfPages(slurp(dir.file("band.pdf"))) == 1);

    // A colour bar that is not a vector figure: refused before any work, nothing written
    const auto bad = runLakecast("tf " + kDemo + " -q -o " + dir.file("b2.svg") + " --colour-bar " +
                                 dir.file("bar.png"));
    CHECK(bad.status == 2);
    CHECK(bad.out.find("--colour-bar " + dir.file("bar.png") + ": expected a .svg or .pdf") !=
          std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir.file("b2.svg")));
    CHECK_FALSE(std::filesystem::exists(dir.file("bar.png")));
}
