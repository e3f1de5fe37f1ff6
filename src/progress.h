// progress.h -- progress of a long command on stderr: a redrawn bar on a terminal, plain
// lines in a log (at most one a second, plus the last), nothing with --quiet.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <ostream>
#include <string>

namespace lakecast {

/// How progress is shown.
enum class ProgressStyle { Off, Bar, Lines };

/// The style for a command: Off when quiet; else LAKECAST_PROGRESS=bar|lines|off if set
/// (to test the bar without a terminal, or to silence it in a log); else Bar when stderr is
/// a terminal (and TERM is not "dumb"), Lines otherwise.
ProgressStyle progressStyle(bool quiet);

/// One task's progress: `total` units (tiles, figures, time steps) of work called `what`
/// ("render", "demo", "histogram"). add() may be called from any thread. The bar is redrawn
/// at most 10 times a second ("\r" + erase line); a log gets a line at most once a second
/// and always the last one ("progress  render 100% (540/540 tiles) in 1.2 s"). Style Off
/// prints nothing.
class Progress {
  public:
    Progress(std::string what, std::string unit, std::uint64_t total, ProgressStyle style,
             std::ostream &out);
    /// Ends the bar's line if finish() was not called (an error on the way; no final state).
    ~Progress();
    Progress(const Progress &) = delete;
    Progress &operator=(const Progress &) = delete;

    /// `n` more units done (thread-safe).
    void add(std::uint64_t n = 1);
    /// Prints a line of its own (the bar is cleared first and drawn again after it).
    void note(const std::string &line);
    /// Draws the final state (100 % if everything was added) and ends the bar's line.
    void finish();
    /// A callback for code that reports (done, total) itself, e.g. renderFrame's tiles:
    /// updates this Progress (its total too). The Progress must outlive the callback.
    std::function<void(std::uint64_t, std::uint64_t)> callback();

    /// The least time between two lines of a log (default 1 s).
    void setLineInterval(double seconds) { m_lineInterval = seconds; }

    std::uint64_t done() const { return m_done.load(); }
    ProgressStyle style() const { return m_style; }

  private:
    void set(std::uint64_t done, std::uint64_t total);
    void draw(bool force);  // with m_mutex held
    std::string text() const;

    using Clock = std::chrono::steady_clock;
    std::string m_what, m_unit;
    std::atomic<std::uint64_t> m_total, m_done{0};
    ProgressStyle m_style;
    std::ostream &m_out;
    std::mutex m_mutex;
    Clock::time_point m_start, m_lastDraw;
    double m_lineInterval = 1.0;
    std::uint64_t m_shown = 0;  // done when last drawn
    bool m_drawn = false, m_finished = false, m_barShown = false;
};

/// A duration as m:ss or h:mm:ss ("?" when not finite or negative), for progress lines.
std::string clockText(double seconds);

}  // namespace lakecast
