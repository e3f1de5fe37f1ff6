// test_tf_json.cpp -- the tf JSON (docs/method.md §3) against an independent recomputation from
// its own exported bins, and the metrics on the demo data.
#include <array>
#include <catch2/catch.hpp>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "render/color_metrics.h"
#include "render/transfer_function.h"
#include "src/tf_setup.h"

using namespace lakecast;

namespace {

// A minimal JSON reader (objects, arrays, numbers, strings, true/false/null): enough to
// read our exports back without trusting our writer's structure.
struct Json {
    enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
    double number = 0.0;
    bool boolean = false;
    std::string text;
    std::vector<Json> items;
    std::map<std::string, Json> members;
    const Json &operator[](const std::string &k) const {
        auto it = members.find(k);
        REQUIRE(it != members.end());
        return it->second;
    }
    const Json &operator[](std::size_t i) const {
        REQUIRE(i < items.size());
        return items[i];
    }
    bool has(const std::string &k) const { return members.count(k) > 0; }
};

struct JsonReader {
    const std::string &s;
    std::size_t p = 0;
    void ws() {
        while (p < s.size() && std::isspace((unsigned char)s[p])) ++p;
    }
    char peek() {
        ws();
        REQUIRE(p < s.size());
        return s[p];
    }
    void expect(char c) {
        REQUIRE(peek() == c);
        ++p;
    }
    std::string str() {
        expect('"');
        std::string out;
        while (true) {
            REQUIRE(p < s.size());
            const char c = s[p++];
            if (c == '"') break;
            if (c == '\\') {
                const char e = s[p++];
                if (e == 'u') {
                    out += '?';
                    p += 4;
                } else {
                    out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
                }
            } else {
                out += c;
            }
        }
        return out;
    }
    Json value() {
        Json j;
        const char c = peek();
        if (c == '{') {
            j.kind = Json::Object;
            ++p;
            if (peek() == '}') {
                ++p;
                return j;
            }
            while (true) {
                const std::string k = str();
                expect(':');
                REQUIRE(j.members.count(k) == 0);  // no duplicate keys
                j.members[k] = value();
                if (peek() == ',') {
                    ++p;
                    continue;
                }
                expect('}');
                return j;
            }
        }
        if (c == '[') {
            j.kind = Json::Array;
            ++p;
            if (peek() == ']') {
                ++p;
                return j;
            }
            while (true) {
                j.items.push_back(value());
                if (peek() == ',') {
                    ++p;
                    continue;
                }
                expect(']');
                return j;
            }
        }
        if (c == '"') {
            j.kind = Json::String;
            j.text = str();
            return j;
        }
        for (const char *lit : {"true", "false", "null"})
            if (s.compare(p, std::strlen(lit), lit) == 0) {
                p += std::strlen(lit);
                j.kind = lit[0] == 'n' ? Json::Null : Json::Bool;
                j.boolean = lit[0] == 't';
                return j;
            }
        j.kind = Json::Number;
        char *end = nullptr;
        j.number = std::strtod(s.c_str() + p, &end);
        REQUIRE(end != s.c_str() + p);
        p = std::size_t(end - s.c_str());
        return j;
    }
};

Json parseJson(const std::string &text) {
    JsonReader r{text};
    Json j = r.value();
    r.ws();
    REQUIRE(r.p == text.size());
    return j;
}

// --- Independent recomputation of docs/method.md §3 from the exported bins ------------------

const char *kPaperHex[] = {"8B00FF", "0000FF", "00FFFF", "008800", "00FF00", "FFFF00",
                           "FF7F00", "FF5500", "FF8888", "FF0000", "880000"};

std::vector<std::array<double, 3>> paperStops() {
    std::vector<std::array<double, 3>> c;
    for (const char *h : kPaperHex) {
        const long x = std::strtol(h, nullptr, 16);
        c.push_back({double((x >> 16) & 255) / 255.0, double((x >> 8) & 255) / 255.0,
                     double(x & 255) / 255.0});
    }
    return c;
}

std::array<double, 3> rampOf(const std::vector<std::array<double, 3>> &c, double u) {
    const int n = int(c.size()) - 1;
    const double s = u * n;
    const int k = std::min(int(std::floor(s)), n - 1);
    const double f = s - k;
    return {(1 - f) * c[k][0] + f * c[k + 1][0], (1 - f) * c[k][1] + f * c[k + 1][1],
            (1 - f) * c[k][2] + f * c[k + 1][2]};
}

void checkAgainstRecomputation(const Json &j, double alphaMin, double alphaMax) {
    const std::string kind = j["tf"].text;
    const auto &bins = j["bins"].items;
    const auto &lut = j["lut"].items;
    const int n = int(bins.size()), p = int(lut.size());
    REQUIRE(j["range"].items.size() == 2);
    const double lo = j["range"][0].number, hi = j["range"][1].number;
    // Bins: edges in data units, counts as exported
    std::vector<double> f(n);
    double total = 0;
    for (int i = 0; i < n; ++i) {
        CHECK(bins[i]["lo"].number == Approx(lo + (hi - lo) * i / n).epsilon(1e-12));
        CHECK(bins[i]["hi"].number == Approx(lo + (hi - lo) * (i + 1) / n).epsilon(1e-12));
        f[i] = bins[i]["count"].number;
        total += f[i];
    }
    // Pixels: largest remainder from real-valued shares (remainders compared as doubles;
    // exact enough for these counts), or the v_q count per bin
    std::vector<int> m(n, 0);
    if (kind == "frequency") {
        std::vector<double> frac(n);
        int given = 0;
        for (int i = 0; i < n; ++i) {
            const double share = p * f[i] / total;
            m[i] = int(std::floor(share));
            frac[i] = share - m[i];
            given += m[i];
        }
        for (; given < p; ++given) {
            int best = -1;
            for (int i = 0; i < n; ++i)
                if (best < 0 || frac[i] > frac[best] + 1e-12) best = i;
            ++m[best];
            frac[best] = -1.0;
        }
    } else {
        for (int q = 0; q < p; ++q) ++m[std::min(int((q + 0.5) / p * n), n - 1)];
    }
    int sum = 0;
    for (int i = 0; i < n; ++i) {
        CHECK(int(bins[i]["pixels"].number) == m[i]);
        sum += m[i];
    }
    CHECK(sum == p);
    std::vector<int> start(n + 1, 0);
    for (int i = 0; i < n; ++i) start[i + 1] = start[i] + m[i];
    // LUT entry by entry
    const auto stops = paperStops();
    int mismatches = 0;
    for (int q = 0; q < p; ++q) {
        const double v = (q + 0.5) / p;
        const int i = std::min(int(v * n), n - 1);
        const double t = v * n - i;
        std::array<double, 3> c;
        double w = v;
        if (kind == "segment") {
            c = rampOf(stops, (i + 0.5) / n);
        } else if (kind == "linear") {
            c = rampOf(stops, (std::min(int(v * p), p - 1) + 0.5) / p);
        } else {
            const double u = (start[i] + t * m[i]) / p;
            w = u;
            c = rampOf(stops, (std::min(int(std::floor(u * p)), p - 1) + 0.5) / p);
        }
        REQUIRE(lut[q].items.size() == 4);
        bool same = true;
        for (int ch = 0; ch < 3; ++ch)
            same = same && int(lut[q][ch].number) == int(std::lround(255 * c[ch]));
        CHECK(lut[q][3].number == Approx(alphaMin + (alphaMax - alphaMin) * w).epsilon(1e-12));
        mismatches += !same;
    }
    CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("tf JSON matches an independent recomputation from its bins", "[tf]") {
    std::mt19937 rng(5);
    for (const char *kind : {"segment", "linear", "frequency"}) {
        for (int trial = 0; trial < 4; ++trial) {
            Histogram h;
            h.lo = -2.0 + trial;
            h.hi = 30.0 + 7 * trial;
            h.counts.resize(10);
            for (auto &c : h.counts) c = rng() % 3 == 0 ? 0 : rng() % 50000;
            h.counts[trial] += 100000;  // a concentrated bin
            const int levels = trial == 3 ? 100 : 256;
            const TransferFunction tf(parseTfKind(kind), h, paperPalette(), levels);
            const Json j = parseJson(tfToJson(tf, {{"metrics", "{\"x\": 1}"}}));
            CAPTURE(kind, trial);
            CHECK(j["tf"].text == kind);
            CHECK(j["levels"].number == levels);
            CHECK(j["metrics"]["x"].number == 1);
            checkAgainstRecomputation(j, 0.02, 0.6);
        }
    }
}

namespace {
bool demoAvailable() {
    return std::filesystem::exists(LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc");
}
}  // namespace

TEST_CASE("demo data: JSON, and the frequency TF beats linear and segment on both metrics",
          "[tf][io]") {
    if (!demoAvailable()) FAIL("data/demo/chaohu_chla.nc is missing");
    const Dataset data = Dataset::open(LAKECAST_SOURCE_DIR "/data/demo/chaohu_chla.nc");
    TfSettings s;
    const TfSetup setup = buildTfSetup(data, s);
    CHECK(setup.warnings.empty());
    CHECK(setup.histogram.total() == setup.stats.valid);
    CHECK(setup.histogram.lo == setup.stats.min);
    CHECK(setup.histogram.hi == setup.stats.max);
    CHECK(setup.depthK == Approx(std::log(4.0) / data.grid().maxDepth()));
    const auto metrics = computeAllTfMetrics(setup);
    REQUIRE(metrics.size() == 3);
    const ColourMetrics &seg = metrics[0], &lin = metrics[1], &freq = metrics[2];
    CHECK(seg.tf == "segment");
    CHECK(freq.tf == "frequency");
    // Segment gives one colour per bin by construction
    CHECK(seg.distinctColoursTopBin == 1);
    // Frequency: the top bin gets about m_top colours; linear about P/N
    const TransferFunction ftf = setup.makeTf(TfKind::Frequency);
    CHECK(freq.distinctColoursTopBin <= ftf.pixels()[freq.topBin]);
    CHECK(lin.distinctColoursTopBin <= 26);
    CHECK(freq.distinctColoursTopBin > lin.distinctColoursTopBin);
    CHECK(freq.distinctColoursTopBin > seg.distinctColoursTopBin);
    CHECK(freq.meanDeltaE > lin.meanDeltaE);
    CHECK(freq.meanDeltaE > seg.meanDeltaE);
    for (const auto &m : metrics) CHECK(m.topBinCount == setup.histogram.counts[m.topBin]);
    const Json j = parseJson(tfJsonWithContext(ftf, setup, &freq));
    checkAgainstRecomputation(j, 0.02, 0.6);
    CHECK(j["variable"].text == data.variable().name);
    CHECK(j["metrics"]["distinct_colours_top_bin"].number == freq.distinctColoursTopBin);
}
