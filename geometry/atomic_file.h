// atomic_file.h -- the one way lakecast writes an output file: a unique temporary in the
// target's folder, every write checked, fsync, then rename over the target.
//
// A reader of the target path sees either the earlier file or the complete new one; a
// failure (disk full, file-size limit, permission, SIGINT/SIGTERM) never leaves a
// half-written target or a stray temporary. Two processes writing the same path at once
// each write their own temporary; the last rename wins and the result is one complete file.
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lakecast {

/// Checks, without writing anything, that `path` can be written: its folder exists and is
/// a folder (not a file), is writable, and `path` itself is not a folder. Throws
/// lakecast::Error naming the path and the reason otherwise. Use it to validate every
/// output of a command before doing the work.
void checkOutputPath(const std::string &path);

/// One staged output file. The constructor creates a unique temporary
/// `<folder>/.<name>.XXXXXX<ext>` (extension kept so format-by-extension libraries work);
/// write() appends with checked writes; commit() flushes to disk (fsync), closes (checked)
/// and renames over the target. The destructor removes the temporary unless committed.
/// While it exists the temporary is registered with a SIGINT/SIGTERM/SIGHUP handler that
/// removes it before the process dies; SIGXFSZ is ignored so that exceeding a file-size
/// limit makes write() fail with EFBIG (reported) instead of killing the process.
/// Every failure throws lakecast::Error: "<path>: <what failed>: <strerror>".
class AtomicFile {
  public:
    explicit AtomicFile(const std::string &path);
    ~AtomicFile();
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &operator=(const AtomicFile &) = delete;

    const std::string &path() const { return m_path; }
    /// The temporary's path, for libraries that open files by name (netCDF, OIIO): they
    /// may truncate and rewrite it; commit() then fsyncs what they wrote.
    const std::string &tempPath() const { return m_tmp; }

    /// Appends bytes to the temporary (loops over short writes; EINTR retried).
    void write(const void *data, std::size_t size);
    void write(std::string_view bytes) { write(bytes.data(), bytes.size()); }
    /// An ostream appending to the temporary; its failures are reported by commit().
    std::ostream &stream();

    /// fsync + close + rename. If the temporary was written by name (tempPath()), pass
    /// minSize > 0 to reject an empty / too-short file. Throws on failure (and removes
    /// the temporary).
    void commit(std::size_t minSize = 0);
    /// Stage 1 of commit without the rename: fsync + close. Used to commit several files
    /// together only once every one of them is complete (writeFilesAtomically).
    void finish(std::size_t minSize = 0);
    /// Stage 2: rename over the target (finish() first if not yet done).
    void rename();

  private:
    void fail(const std::string &what, int err);
    void discard() noexcept;

    std::string m_path, m_tmp;
    std::string m_error;  // the first failure, reported again by finish()/commit()
    int m_fd = -1;
    int m_slot = -1;  // signal-cleanup registry slot
    bool m_finished = false, m_committed = false;
    struct Stream;
    Stream *m_stream = nullptr;
};

/// Writes `bytes` to `path` atomically (AtomicFile).
void writeFileAtomically(const std::string &path, std::string_view bytes);

/// Writes `path` atomically with what `fill` puts into the stream.
void writeFileAtomically(const std::string &path, const std::function<void(std::ostream &)> &fill);

/// Writes several files as one step: every target is checked, every temporary is
/// written and synced, and only then are they renamed into place. If any fails, none of
/// the targets is touched (so a failing --csv does not replace the earlier -o image).
void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>> &pathAndBytes);

/// Paths removed by the SIGINT/SIGTERM/SIGHUP handler of AtomicFile if the process is
/// killed while this object lives: the files (unlink), then the folders (rmdir, so a
/// folder goes only once the files in it are gone; the last added first). For a staging
/// folder whose files are complete but not yet moved into place (the demo's output).
/// release() (or the destructor) takes the paths off the list; nothing is removed then.
class SignalCleanup {
  public:
    SignalCleanup() = default;
    ~SignalCleanup();
    SignalCleanup(const SignalCleanup &) = delete;
    SignalCleanup &operator=(const SignalCleanup &) = delete;
    void addFile(const std::string &path);
    void addFolder(const std::string &path);
    void release() noexcept;

  private:
    std::vector<int> m_slots;
};

/// Installs the signal handling described at AtomicFile for every signal whose
/// disposition is the default (AtomicFile calls it each time; other handlers are left alone).
void installOutputSignalHandlers();

}  // namespace lakecast
