#include "src/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lakecast {

ProgressStyle progressStyle(bool quiet) {
    if (quiet) return ProgressStyle::Off;
    if (const char *env = std::getenv("LAKECAST_PROGRESS")) {
        if (std::strcmp(env, "bar") == 0) return ProgressStyle::Bar;
        if (std::strcmp(env, "lines") == 0) return ProgressStyle::Lines;
        if (std::strcmp(env, "off") == 0) return ProgressStyle::Off;
    }
    if (!::isatty(STDERR_FILENO)) return ProgressStyle::Lines;
    const char *term = std::getenv("TERM");
    return term && std::strcmp(term, "dumb") == 0 ? ProgressStyle::Lines : ProgressStyle::Bar;
}

Progress::Progress(std::string what, std::string unit, std::uint64_t total, ProgressStyle style,
                   std::ostream &out)
    : m_what(std::move(what)),
      m_unit(std::move(unit)),
      m_total(total),
      m_style(style),
      m_out(out),
      m_start(Clock::now()),
      m_lastDraw(m_start) {}

Progress::~Progress() {
    // Not finished (an error on the way): end the bar's line, print no final state
    if (m_style == ProgressStyle::Bar && m_barShown && !m_finished) {
        try {
            m_out << "\n" << std::flush;
        } catch (...) {
        }
    }
}

void Progress::add(std::uint64_t n) {
    m_done += n;
    if (m_style == ProgressStyle::Off) return;
    std::unique_lock<std::mutex> lock(m_mutex, std::try_to_lock);
    if (lock.owns_lock()) draw(false);  // a busy drawer draws soon enough
}

void Progress::set(std::uint64_t done, std::uint64_t total) {
    m_total = total;
    m_done = done;
    if (m_style == ProgressStyle::Off) return;
    std::unique_lock<std::mutex> lock(m_mutex, std::try_to_lock);
    if (lock.owns_lock()) draw(false);
}

std::function<void(std::uint64_t, std::uint64_t)> Progress::callback() {
    return [this](std::uint64_t done, std::uint64_t total) { set(done, total); };
}

void Progress::note(const std::string &line) {
    if (m_style == ProgressStyle::Off) {
        m_out << line << "\n";
        return;
    }
    std::lock_guard<std::mutex> lock(m_mutex);
    if (m_style == ProgressStyle::Bar && m_barShown) m_out << "\r\033[K";
    m_out << line << "\n";
    m_barShown = false;
    if (m_style == ProgressStyle::Bar && m_drawn && !m_finished) draw(true);
    m_out << std::flush;
}

void Progress::finish() {
    if (m_style == ProgressStyle::Off) return;
    std::lock_guard<std::mutex> lock(m_mutex);
    if (m_finished) return;
    if (!(m_style == ProgressStyle::Lines && m_drawn && m_shown == m_done.load())) draw(true);
    m_finished = true;
    if (m_style == ProgressStyle::Bar) m_out << "\n" << std::flush;
}

std::string clockText(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const long s = long(std::lround(seconds));
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
    return buf;
}

std::string Progress::text() const {
    const std::uint64_t total = m_total.load(), done = std::min(m_done.load(), total);
    const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
    const double frac = total > 0 ? double(done) / double(total) : 1.0;
    char buf[200];
    if (done >= total) {
        std::snprintf(buf, sizeof buf, "%3d%% (%llu/%llu %s) in %.1f s",
                      int(std::floor(frac * 100)), (unsigned long long)done,
                      (unsigned long long)total, m_unit.c_str(), elapsed);
    } else {
        const double eta = done > 0 ? elapsed * double(total - done) / double(done) : NAN;
        std::snprintf(buf, sizeof buf, "%3d%% (%llu/%llu %s), %.1f s, ETA %s",
                      int(std::floor(frac * 100)), (unsigned long long)done,
                      (unsigned long long)total, m_unit.c_str(), elapsed, clockText(eta).c_str());
    }
    return buf;
}

void Progress::draw(bool force) {
    if (m_finished) return;
    const auto now = Clock::now();
    const double since = std::chrono::duration<double>(now - m_lastDraw).count();
    const bool bar = m_style == ProgressStyle::Bar;
    // A log's first line comes after a second (a quick task prints only its last line)
    if (!force && since < (bar ? 0.1 : m_lineInterval)) return;
    m_lastDraw = now;
    m_drawn = true;
    m_shown = m_done.load();
    if (bar) {
        const std::uint64_t total = m_total.load(), done = std::min(m_done.load(), total);
        const int width = 30;
        const int filled = total > 0 ? int(double(width) * double(done) / double(total)) : width;
        std::string b(std::size_t(filled), '#');
        b.append(std::size_t(width - filled), '-');
        char head[32];
        std::snprintf(head, sizeof head, "%-9s [", m_what.c_str());
        m_out << "\r\033[K" << head << b << "] " << text() << std::flush;
        m_barShown = true;
    } else {
        char head[32];
        std::snprintf(head, sizeof head, "progress  %s ", m_what.c_str());
        m_out << head << text() << "\n" << std::flush;
    }
}

}  // namespace lakecast
