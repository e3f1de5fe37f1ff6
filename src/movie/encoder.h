// encoder.h -- H.264 MP4 through the ffmpeg program: raw RGB frames piped to its stdin.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/framebuffer.h"

namespace lakecast {

struct EncoderOptions {
    std::string program = "ffmpeg";  // looked up on PATH unless it holds a '/'
    int width = 0, height = 0;       // of the frames given; odd sizes lose their last row/column
    double fps = 24.0;
    int crf = 18;
    std::string preset = "medium";
};

/// One MP4 being encoded: libx264, yuv420p, -crf 18, BT.709 matrix / primaries / transfer
/// tags, +faststart, even width and height (an odd size is cropped by one pixel). ffmpeg
/// writes to a temporary name in the target's folder; finish() renames it into place, so a
/// failure or a kill never leaves a partial target. SIGPIPE is ignored while an encoder
/// lives, so a dying ffmpeg shows as an error with its stderr, not a silent exit.
class AtomicFile;

class FfmpegEncoder {
  public:
    /// Starts ffmpeg. Throws lakecast::Error if it cannot be started (not installed, not on
    /// PATH) or the target folder does not exist.
    FfmpegEncoder(const std::string &outputPath, const EncoderOptions &options);
    /// Without a successful finish(): stops ffmpeg and removes the temporary file.
    ~FfmpegEncoder();
    FfmpegEncoder(const FfmpegEncoder &) = delete;
    FfmpegEncoder &operator=(const FfmpegEncoder &) = delete;

    /// One frame: width * height * 3 bytes, sRGB, rows top to bottom. Throws lakecast::Error
    /// (with the tail of ffmpeg's stderr) if ffmpeg has stopped.
    void writeFrame(const std::uint8_t *rgb);
    void writeFrame(const Framebuffer &fb);
    /// Closes the pipe, waits for ffmpeg and moves the file into place. Throws lakecast::Error
    /// with ffmpeg's exit status and the tail of its stderr if it failed.
    void finish();

    int framesWritten() const { return m_frames; }
    /// The ffmpeg command line (for logs).
    const std::string &commandLine() const { return m_commandLine; }

  private:
    [[noreturn]] void fail(const std::string &what);
    int waitChild();
    std::string stderrTail() const;
    void abort();

    std::string m_output, m_tmp, m_errPath, m_commandLine;
    EncoderOptions m_options;
    pid_t m_pid = -1;
    int m_pipe = -1, m_errFd = -1;
    int m_frames = 0;
    bool m_finished = false;
    std::vector<std::uint8_t> m_rgb;
    std::unique_ptr<AtomicFile> m_file;
};

/// The 8-bit sRGB colour of a pixel as a PNG frame stores it (straight colour s, alpha a)
/// composited over black, so movies made directly and from PNG frames get the same bytes.
inline std::uint8_t compositeOverBlack(std::uint8_t s, std::uint8_t a) {
    return std::uint8_t((unsigned(s) * unsigned(a) + 127u) / 255u);
}

/// A Framebuffer (linear, premultiplied) as 8-bit sRGB over black: quantised exactly as a
/// PNG frame (straight alpha) and then compositeOverBlack. `out` gets width*height*3 bytes.
void framebufferToRgb8(const Framebuffer &fb, std::vector<std::uint8_t> &out);

}  // namespace lakecast
