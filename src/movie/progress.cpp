#include "src/movie/progress.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "src/progress.h"

namespace lakecast {

std::uint64_t peakRssBytes() {
    struct rusage ru {};
    if (::getrusage(RUSAGE_SELF, &ru) != 0) return 0;
    return std::uint64_t(ru.ru_maxrss) * 1024u;  // Linux: kilobytes
}

bool MovieProgress::stderrIsTty() {
    if (!::isatty(STDERR_FILENO)) return false;
    const char *term = std::getenv("TERM");
    return !(term && std::strcmp(term, "dumb") == 0);
}

MovieProgress::MovieProgress(int total, std::ostream *out, bool tty)
    : m_total(total), m_out(out), m_tty(tty), m_start(Clock::now()), m_lastDraw(m_start) {}

void MovieProgress::frameDone(int frame, double frameMs, double renderMs, bool cached) {
    ++m_done;
    m_lastFrame = frame;
    m_frameMs += frameMs;
    if (cached) {
        m_cachedMs += renderMs;
        ++m_cached;
    } else {
        m_uncachedMs += renderMs;
        ++m_uncached;
    }
    draw(m_done == m_total);
}

void MovieProgress::draw(bool force) {
    if (!m_out) return;
    const auto now = Clock::now();
    const double sinceDraw = std::chrono::duration<double>(now - m_lastDraw).count();
    if (!force && sinceDraw < (m_tty ? 0.1 : 1.0) && m_drawn) return;
    m_lastDraw = now;
    m_drawn = true;
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    const double rate = elapsed > 0 ? m_done / elapsed : 0.0;
    const double eta = rate > 0 ? (m_total - m_done) / rate : NAN;
    char stats[160];
    std::snprintf(stats, sizeof stats, "frame %d/%d  %.2f frames/s  ETA %s", m_done, m_total, rate,
                  clockText(eta).c_str());
    if (m_tty) {
        const int width = 30;
        const int filled = m_total > 0 ? int(double(width) * m_done / m_total) : width;
        std::string bar(std::size_t(filled), '#');
        bar.append(std::size_t(width - filled), '-');
        *m_out << "\r\033[K[" << bar << "] " << stats << std::flush;
    } else {
        *m_out << "movie     " << stats << " (last: frame " << m_lastFrame << ")\n" << std::flush;
    }
}

void MovieProgress::finish(int skipped) {
    if (!m_out) return;
    if (m_tty && m_drawn) *m_out << "\n";
    const double wall = std::chrono::duration<double>(Clock::now() - m_start).count();
    char buf[512];
    std::snprintf(buf, sizeof buf, "summary   %d frames in %.2f s wall, %.1f ms per frame", m_done,
                  wall, meanFrameMs());
    *m_out << buf;
    if (skipped > 0) *m_out << " (" << skipped << " already complete, skipped)";
    *m_out << "\n";
    if (m_uncached + m_cached > 0) {
        *m_out << "render    ";
        if (m_uncached) {
            std::snprintf(buf, sizeof buf, "%.1f ms per uncached frame (%d)",
                          meanUncachedRenderMs(), m_uncached);
            *m_out << buf;
        }
        if (m_cached) {
            std::snprintf(buf, sizeof buf,
                          "%s%.1f ms per cached frame (%d, rays and intervals reused)",
                          m_uncached ? ", " : "", meanCachedRenderMs(), m_cached);
            *m_out << buf;
        }
        *m_out << "\n";
    }
    std::snprintf(buf, sizeof buf, "memory    peak %.1f MiB (getrusage ru_maxrss)\n",
                  double(peakRssBytes()) / (1024.0 * 1024.0));
    *m_out << buf << std::flush;
}

}  // namespace lakecast
