// progress.h -- a movie's progress on stderr (a redrawn bar on a terminal, plain lines
// otherwise) and its summary (frames, wall time, ms per frame, peak memory).
#pragma once

#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace lakecast {

/// Peak resident set size of this process in bytes (getrusage ru_maxrss).
std::uint64_t peakRssBytes();

class MovieProgress {
  public:
    /// `total` frames to render in this run; `out` null = silent. `tty` redraws one bar line
    /// (ANSI erase), otherwise at most one plain line per second plus the last.
    MovieProgress(int total, std::ostream *out, bool tty);
    /// Whether stderr is a terminal that can redraw a line.
    static bool stderrIsTty();

    /// One frame done: its index, its wall time, and its render time split by whether the
    /// camera-fixed work came from the FrameCache.
    void frameDone(int frame, double frameMs, double renderMs, bool cached);
    /// Ends the bar and prints the summary; `skipped` frames were already complete.
    void finish(int skipped);

    int done() const { return m_done; }
    double meanFrameMs() const { return m_done ? m_frameMs / m_done : 0.0; }
    double meanCachedRenderMs() const { return m_cached ? m_cachedMs / m_cached : 0.0; }
    double meanUncachedRenderMs() const { return m_uncached ? m_uncachedMs / m_uncached : 0.0; }

  private:
    void draw(bool force);

    using Clock = std::chrono::steady_clock;
    int m_total = 0, m_done = 0, m_lastFrame = -1;
    std::ostream *m_out = nullptr;
    bool m_tty = false;
    Clock::time_point m_start, m_lastDraw;
    double m_frameMs = 0, m_cachedMs = 0, m_uncachedMs = 0;
    int m_cached = 0, m_uncached = 0;
    bool m_drawn = false;
};

}  // namespace lakecast
