// atomic_file.cpp -- unique temporary + checked writes + fsync + rename; signal cleanup.
#include "geometry/atomic_file.h"

#include <fcntl.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <streambuf>

#include "geometry/error.h"

namespace lakecast {
namespace {

// --- registry of live temporaries, read by the signal handler -------------------------
// Fixed storage so the handler touches no heap and calls only unlink() (async-signal-safe).
constexpr int kSlots = 128;
constexpr int kFree = 0, kBusy = 1, kLive = 2, kLiveFolder = 3;
std::atomic<int> g_state[kSlots];
char g_paths[kSlots][PATH_MAX];

int registerPath(const std::string &tmp, int kind) {
    if (tmp.size() >= PATH_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (g_state[i].compare_exchange_strong(expected, kBusy)) {
            std::memcpy(g_paths[i], tmp.c_str(), tmp.size() + 1);
            g_state[i].store(kind);
            return i;
        }
    }
    return -1;  // more than kSlots temporaries at once: still written, just not signal-cleaned
}

int registerTemp(const std::string &tmp) { return registerPath(tmp, kLive); }

void unregisterTemp(int slot) {
    if (slot >= 0) g_state[slot].store(kFree);
}

extern "C" void removeTempsAndReraise(int sig) {
    // Files first, then the (now empty) staging folders, the last registered first.
    for (int i = 0; i < kSlots; ++i)
        if (g_state[i].load() == kLive) ::unlink(g_paths[i]);
    for (int i = kSlots - 1; i >= 0; --i)
        if (g_state[i].load() == kLiveFolder) ::rmdir(g_paths[i]);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

std::string errnoText(int err) { return std::strerror(err); }

std::string folderOf(const std::string &path) {
    const std::filesystem::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

/// `.name.XXXXXX.ext` beside the target (the extension kept for format-by-extension).
std::string tempName(const std::string &path, std::mt19937_64 &rng) {
    const std::filesystem::path p(path);
    std::string stem = p.stem().string(), ext = p.extension().string();
    if (stem.size() > 180) stem.resize(180);  // stay below NAME_MAX with the suffix
    if (ext.size() > 32) ext.clear();
    static const char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    std::string rnd(6, 'x');
    for (char &c : rnd) c = kChars[rng() % (sizeof kChars - 1)];
    const std::string name = "." + stem + "." + rnd + ext;
    return p.has_parent_path() ? (p.parent_path() / name).string() : name;
}

std::mt19937_64 &threadRng() {
    static std::atomic<unsigned long long> counter{0};
    thread_local std::mt19937_64 rng([] {
        std::random_device rd;
        std::seed_seq seq{rd(), rd(), unsigned(::getpid()), unsigned(counter.fetch_add(1)),
                          unsigned(std::chrono::steady_clock::now().time_since_epoch().count())};
        return std::mt19937_64(seq);
    }());
    return rng;
}

}  // namespace

void installOutputSignalHandlers() {
    // Checked on every AtomicFile (a few syscalls): a handler someone else installed, or
    // restored, is respected, and ours is (re)installed wherever the default is in force.
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) == 0 && !(old.sa_flags & SA_SIGINFO) &&
            old.sa_handler == SIG_DFL) {
            struct sigaction sa {};
            sa.sa_handler = removeTempsAndReraise;
            sigemptyset(&sa.sa_mask);
            ::sigaction(sig, &sa, nullptr);
        }
    }
    // Exceeding RLIMIT_FSIZE: let write() fail with EFBIG instead of dying.
    struct sigaction old {};
    if (::sigaction(SIGXFSZ, nullptr, &old) == 0 && !(old.sa_flags & SA_SIGINFO) &&
        old.sa_handler == SIG_DFL)
        ::signal(SIGXFSZ, SIG_IGN);
}

void checkOutputPath(const std::string &path) {
    if (path.empty()) throw Error("output path is empty");
    const std::string dir = folderOf(path);
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0) {
        const int err = errno;
        if (err == ENOENT) throw Error(path + ": output folder '" + dir + "' does not exist");
        if (err == ENOTDIR)
            throw Error(path + ": output folder '" + dir +
                        "' is not a folder (a part of that path is a file)");
        throw Error(path + ": cannot use output folder '" + dir + "': " + errnoText(err));
    }
    if (!S_ISDIR(st.st_mode))
        throw Error(path + ": output folder '" + dir + "' is a file, not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw Error(path + ": cannot write in folder '" + dir + "': " + errnoText(errno));
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw Error(path + ": is a folder; expected a file name");
}

// --- the ostream over the temporary's fd ----------------------------------------------
struct AtomicFile::Stream : std::streambuf {
    explicit Stream(AtomicFile &f) : file(f), os(this) { setp(buf, buf + sizeof buf); }
    int flushBuffer() {
        const std::size_t n = std::size_t(pptr() - pbase());
        if (n == 0) return 0;
        try {
            file.write(pbase(), n);
        } catch (const Error &e) {
            error = e.what();
            return -1;
        }
        setp(buf, buf + sizeof buf);
        return 0;
    }
    int_type overflow(int_type ch) override {
        if (flushBuffer() != 0) return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    int sync() override { return flushBuffer(); }

    AtomicFile &file;
    std::ostream os;
    std::string error;  // the first write failure, rethrown by commit()
    char buf[1 << 16];
};

AtomicFile::AtomicFile(const std::string &path) : m_path(path) {
    installOutputSignalHandlers();
    checkOutputPath(path);
    auto &rng = threadRng();
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::string tmp = tempName(path, rng);
        // Register before creating so a signal between the two cannot leak the file.
        const int slot = registerTemp(tmp);
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            m_tmp = tmp;
            m_fd = fd;
            m_slot = slot;
            return;
        }
        const int err = errno;
        unregisterTemp(slot);
        if (err == EEXIST) continue;
        throw Error(path + ": cannot create a temporary file in '" + folderOf(path) +
                    "': " + errnoText(err));
    }
    throw Error(path + ": cannot create a unique temporary file in '" + folderOf(path) + "'");
}

AtomicFile::~AtomicFile() {
    discard();
    delete m_stream;
}

void AtomicFile::discard() noexcept {
    if (m_committed) return;
    if (m_fd >= 0) ::close(m_fd);
    m_fd = -1;
    if (!m_tmp.empty()) ::unlink(m_tmp.c_str());
    unregisterTemp(m_slot);
    m_slot = -1;
    m_committed = true;  // nothing left to clean
}

void AtomicFile::fail(const std::string &what, int err) {
    discard();
    if (m_error.empty()) m_error = m_path + ": " + what + (err ? ": " + errnoText(err) : "");
    throw Error(m_error);
}

void AtomicFile::write(const void *data, std::size_t size) {
    if (m_fd < 0) throw Error(m_path + ": write after the file was closed");
    const char *p = static_cast<const char *>(data);
    while (size > 0) {
        const ssize_t n = ::write(m_fd, p, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            fail("cannot write", errno);
        }
        if (n == 0) fail("cannot write (no progress)", 0);
        p += n;
        size -= std::size_t(n);
    }
}

std::ostream &AtomicFile::stream() {
    if (!m_stream) m_stream = new Stream(*this);
    return m_stream->os;
}

void AtomicFile::finish(std::size_t minSize) {
    if (m_finished) return;
    if (!m_error.empty()) throw Error(m_error);  // an earlier write failed (stream())
    if (m_committed) throw Error(m_path + ": the output was already discarded");
    if (m_stream) {
        m_stream->os.flush();
        if (!m_stream->error.empty() || !m_stream->os) {
            const std::string why =
                m_stream->error.empty() ? m_path + ": cannot write" : m_stream->error;
            discard();
            throw Error(why);
        }
    }
    const int fd = m_fd;
    m_fd = -1;
    if (::close(fd) != 0) fail("cannot write (close failed)", errno);
    // Sync what is at the temporary's name now (a library may have rewritten it by name).
    const int rfd = ::open(m_tmp.c_str(), O_RDONLY | O_CLOEXEC);
    if (rfd < 0) fail("the temporary file vanished", errno);
    struct stat st {};
    const bool statOk = ::fstat(rfd, &st) == 0;
    const int statErr = errno;
    const bool syncOk = ::fsync(rfd) == 0;
    const int syncErr = errno;
    ::close(rfd);
    if (!statOk) fail("cannot check the written file", statErr);
    if (!syncOk) fail("cannot flush to disk", syncErr);
    if (std::size_t(st.st_size) < minSize)
        fail("the written file is incomplete (" + std::to_string(st.st_size) + " bytes)", 0);
    m_finished = true;
}

void AtomicFile::rename() {
    finish();
    if (::rename(m_tmp.c_str(), m_path.c_str()) != 0)
        fail("cannot move the finished file into place", errno);
    m_committed = true;
    unregisterTemp(m_slot);
    m_slot = -1;
    // Make the rename itself durable (best effort: some file systems refuse).
    const int dfd = ::open(folderOf(m_path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

void AtomicFile::commit(std::size_t minSize) {
    finish(minSize);
    rename();
}

void writeFileAtomically(const std::string &path, std::string_view bytes) {
    AtomicFile f(path);
    f.write(bytes);
    f.commit();
}

void writeFileAtomically(const std::string &path, const std::function<void(std::ostream &)> &fill) {
    AtomicFile f(path);
    fill(f.stream());
    f.commit();
}

void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>> &pathAndBytes) {
    for (const auto &pb : pathAndBytes) checkOutputPath(pb.first);
    std::vector<std::unique_ptr<AtomicFile>> files;
    for (const auto &pb : pathAndBytes) {
        files.push_back(std::make_unique<AtomicFile>(pb.first));
        files.back()->write(pb.second);
        files.back()->finish();
    }
    for (auto &f : files) f->rename();
}

SignalCleanup::~SignalCleanup() { release(); }

void SignalCleanup::addFile(const std::string &path) {
    installOutputSignalHandlers();
    m_slots.push_back(registerPath(path, kLive));
}

void SignalCleanup::addFolder(const std::string &path) {
    installOutputSignalHandlers();
    m_slots.push_back(registerPath(path, kLiveFolder));
}

void SignalCleanup::release() noexcept {
    for (int slot : m_slots) unregisterTemp(slot);
    m_slots.clear();
}

}  // namespace lakecast
