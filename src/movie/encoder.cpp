#include "src/movie/encoder.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "geometry/atomic_file.h"
#include "geometry/error.h"

extern char **environ;

namespace lakecast {
namespace {

std::uint8_t quantise(float v) { return std::uint8_t(std::clamp(v, 0.f, 1.f) * 255.f + 0.5f); }

// SIGPIPE is ignored while an encoder lives (one or more), so a write to a dead ffmpeg
// returns EPIPE and is reported; SIGINT / SIGTERM are AtomicFile's (the temporary goes).
struct sigaction g_oldPipe;
int g_installed = 0;

void ignoreSigpipe() {
    if (g_installed++) return;
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    ::sigaction(SIGPIPE, &ign, &g_oldPipe);
}

void restoreSigpipe() {
    if (g_installed == 0 || --g_installed) return;
    ::sigaction(SIGPIPE, &g_oldPipe, nullptr);
}

std::string fmtFps(double fps) {
    std::ostringstream os;
    os.precision(10);
    os << fps;
    return os.str();
}

}  // namespace

void framebufferToRgb8(const Framebuffer &fb, std::vector<std::uint8_t> &out) {
    const std::size_t n = std::size_t(fb.width) * fb.height;
    out.resize(n * 3);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec4 p = fb.rgba[i];
        const float a = std::clamp(p.a, 0.f, 1.f);
        const std::uint8_t a8 = quantise(a);
        for (int c = 0; c < 3; ++c) {
            const std::uint8_t s8 = quantise(a > 0.f ? linearToSrgb(p[c] / a) : 0.f);
            out[3 * i + c] = a8 == 255 ? s8 : compositeOverBlack(s8, a8);
        }
    }
}

FfmpegEncoder::FfmpegEncoder(const std::string &outputPath, const EncoderOptions &options)
    : m_output(outputPath), m_options(options) {
    namespace fs = std::filesystem;
    const int w = options.width & ~1, h = options.height & ~1;
    if (w < 2 || h < 2)
        throw Error(outputPath + ": an H.264 movie needs at least 2x2 pixels, found " +
                    std::to_string(options.width) + "x" + std::to_string(options.height));
    // ffmpeg writes to a unique temporary beside the target (removed on failure or a signal)
    m_file = std::make_unique<AtomicFile>(outputPath);
    m_tmp = m_file->tempPath();

    // ffmpeg's stderr goes to a file (a pipe could fill up and block it while we write)
    std::string errTemplate = (fs::temp_directory_path() / "lakecast-ffmpeg-XXXXXX").string();
    std::vector<char> buf(errTemplate.begin(), errTemplate.end());
    buf.push_back(0);
    m_errFd = ::mkstemp(buf.data());
    if (m_errFd < 0)
        throw Error("movie: cannot create a temporary file for ffmpeg's messages in " +
                    fs::temp_directory_path().string() + ": " + std::strerror(errno));
    m_errPath = buf.data();

    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    const std::vector<std::string> args = {
        options.program, "-hide_banner", "-nostats", "-loglevel", "error", "-y",
        // input: raw sRGB frames on stdin
        "-f", "rawvideo", "-pix_fmt", "rgb24", "-video_size", size, "-framerate",
        fmtFps(options.fps), "-i", "pipe:0", "-an",
        // RGB -> Y'CbCr with the BT.709 matrix, limited range, 4:2:0
        "-vf", "scale=out_color_matrix=bt709:out_range=tv,format=yuv420p",
        // H.264
        "-c:v", "libx264", "-preset", options.preset, "-crf", std::to_string(options.crf),
        "-pix_fmt", "yuv420p", "-color_primaries", "bt709", "-color_trc", "bt709", "-colorspace",
        "bt709", "-color_range", "tv", "-movflags", "+faststart", "-f", "mp4", m_tmp};
    for (const auto &a : args) m_commandLine += (m_commandLine.empty() ? "" : " ") + a;
    std::vector<char *> argv;
    for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
    argv.push_back(nullptr);

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        const std::string why = std::strerror(errno);
        ::close(m_errFd);
        ::unlink(m_errPath.c_str());
        throw Error("movie: cannot create a pipe to ffmpeg: " + why);
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, m_errFd, 2);
    ignoreSigpipe();
    const int rc =
        ::posix_spawnp(&m_pid, options.program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
        ::close(fds[1]);
        ::close(m_errFd);
        ::unlink(m_errPath.c_str());
        m_pid = -1;
        restoreSigpipe();
        m_file.reset();
        throw Error("movie: cannot run '" + options.program + "' (" + std::strerror(rc) +
                    "): MP4 movies are encoded by the ffmpeg program; install it (Debian: "
                    "apt-get install ffmpeg) or write a frame folder instead (-o DIR/)");
    }
    m_pipe = fds[1];
    m_rgb.reserve(std::size_t(w) * h * 3);
}

FfmpegEncoder::~FfmpegEncoder() {
    if (!m_finished) abort();
}

void FfmpegEncoder::abort() {
    if (m_pipe >= 0) {
        ::close(m_pipe);
        m_pipe = -1;
    }
    if (m_pid > 0) {
        ::kill(m_pid, SIGTERM);  // our own child: it would otherwise finish a partial file
        int status = 0;
        while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
        }
        m_pid = -1;
    }
    m_file.reset();  // removes the temporary
    if (m_errFd >= 0) {
        ::close(m_errFd);
        m_errFd = -1;
        ::unlink(m_errPath.c_str());
    }
    m_finished = true;
    restoreSigpipe();
}

int FfmpegEncoder::waitChild() {
    int status = 0;
    while (::waitpid(m_pid, &status, 0) < 0) {
        if (errno != EINTR) {
            status = -1;
            break;
        }
    }
    m_pid = -1;
    return status;
}

std::string FfmpegEncoder::stderrTail() const {
    std::ifstream in(m_errPath, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    // The last 12 lines, at most 2000 characters
    std::size_t start = text.size();
    int lines = 0;
    while (start > 0 && lines < 12) {
        --start;
        if (text[start] == '\n') ++lines;
    }
    if (lines >= 12) ++start;
    if (text.size() - start > 2000) start = text.size() - 2000;
    return text.substr(start);
}

void FfmpegEncoder::fail(const std::string &what) {
    int status = -1;
    if (m_pipe >= 0) {
        ::close(m_pipe);
        m_pipe = -1;
    }
    if (m_pid > 0) status = waitChild();
    std::string exitText = "did not finish";
    if (status != -1 && WIFEXITED(status))
        exitText = "exit status " + std::to_string(WEXITSTATUS(status));
    else if (status != -1 && WIFSIGNALED(status))
        exitText = "killed by signal " + std::to_string(WTERMSIG(status));
    const std::string tail = stderrTail();
    abort();
    throw Error("movie: ffmpeg failed (" + exitText + ") " + what + " " + m_output +
                (tail.empty() ? std::string(" (it printed nothing)")
                              : ":\n" + tail + "\n(command: " + m_commandLine + ")"));
}

void FfmpegEncoder::writeFrame(const std::uint8_t *rgb) {
    if (m_finished || m_pipe < 0) throw std::logic_error("FfmpegEncoder: write after finish");
    const int w = m_options.width & ~1, h = m_options.height & ~1;
    const std::uint8_t *data = rgb;
    if (w != m_options.width || h != m_options.height) {
        m_rgb.resize(std::size_t(w) * h * 3);
        for (int y = 0; y < h; ++y)
            std::memcpy(&m_rgb[std::size_t(y) * w * 3], rgb + std::size_t(y) * m_options.width * 3,
                        std::size_t(w) * 3);
        data = m_rgb.data();
    }
    std::size_t left = std::size_t(w) * h * 3;
    while (left > 0) {
        const ssize_t n = ::write(m_pipe, data, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("while encoding frame " + std::to_string(m_frames) + " of");
        }
        data += n;
        left -= std::size_t(n);
    }
    ++m_frames;
}

void FfmpegEncoder::writeFrame(const Framebuffer &fb) {
    if (fb.width != m_options.width || fb.height != m_options.height)
        throw Error("movie: frame " + std::to_string(m_frames) + " is " + std::to_string(fb.width) +
                    "x" + std::to_string(fb.height) + ", the movie is " +
                    std::to_string(m_options.width) + "x" + std::to_string(m_options.height));
    std::vector<std::uint8_t> rgb;
    framebufferToRgb8(fb, rgb);
    writeFrame(rgb.data());
}

void FfmpegEncoder::finish() {
    if (m_finished) return;
    ::close(m_pipe);
    m_pipe = -1;
    const int status = waitChild();
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        // Report as fail() does (the child is already reaped)
        std::string exitText = "did not finish";
        if (status != -1 && WIFEXITED(status))
            exitText = "exit status " + std::to_string(WEXITSTATUS(status));
        else if (status != -1 && WIFSIGNALED(status))
            exitText = "killed by signal " + std::to_string(WTERMSIG(status));
        const std::string tail = stderrTail();
        abort();
        throw Error("movie: ffmpeg failed (" + exitText + ") writing " + m_output +
                    (tail.empty() ? std::string(" (it printed nothing)")
                                  : ":\n" + tail + "\n(command: " + m_commandLine + ")"));
    }
    try {
        m_file->commit(1);  // fsync and rename over the target; an empty file is an error
    } catch (...) {
        abort();
        throw;
    }
    m_tmp.clear();
    ::close(m_errFd);
    m_errFd = -1;
    ::unlink(m_errPath.c_str());
    m_finished = true;
    restoreSigpipe();
}

}  // namespace lakecast
