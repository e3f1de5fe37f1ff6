// frame_store.h -- a movie's frame folder: numbered PNG / EXR frames and a manifest, so that
// shards can render into it in parallel, a killed run can resume, and --encode assembles it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/framebuffer.h"
#include "render/image_io.h"

namespace lakecast {

/// What a frame folder holds (movie.toml in the folder): enough to check that a resumed or
/// sharded run renders the same movie, and for --encode to assemble it.
struct FrameManifest {
    int frames = 0;
    double fps = 24.0;
    int width = 0, height = 0;
    std::string format = "png";  // png | exr
    std::string key;             // hash of everything that decides the pixels
    std::string description;     // human-readable summary (data, variable, steps)
};

/// A folder of frames frame_000000.png, frame_000001.png, ... . Every frame is written to a
/// temporary name and renamed, so a frame that exists under its name is complete.
class FrameFolder {
  public:
    /// Creates the folder if missing. Throws lakecast::Error if it cannot.
    explicit FrameFolder(std::string path);

    const std::string &path() const { return m_path; }
    /// "frame_000042.png" inside the folder.
    std::string framePath(int frame, const std::string &format) const;
    bool hasFrame(int frame, const std::string &format) const;
    /// Deletes the temporaries a killed run left for these frames (".frame_000042.XXXXXX.png":
    /// SIGKILL leaves no chance to clean up). Only the frames this run renders, so another
    /// shard's live temporaries are never touched. Returns how many were removed.
    int removeStaleTemporaries(const std::vector<int> &frames, const std::string &format) const;
    /// Writes a frame atomically (temporary name, rename).
    void writeFrame(int frame, const std::string &format, const Framebuffer &fb,
                    const ImageMetadata &metadata) const;
    /// Reads a frame as 8-bit sRGB over black (as framebufferToRgb8 makes it), width*height*3
    /// bytes. Throws lakecast::Error if it is missing, unreadable or of another size.
    void readFrameRgb8(int frame, const std::string &format, int width, int height,
                       std::vector<std::uint8_t> &rgb) const;

    bool hasManifest() const;
    /// Throws lakecast::Error naming the folder if there is no readable manifest.
    FrameManifest readManifest() const;
    /// Writes movie.toml atomically (concurrent shards write the same content).
    void writeManifest(const FrameManifest &m) const;

  private:
    std::string m_path;
};

/// 64-bit FNV-1a of a text, as 16 hex digits (the manifest's key).
std::string hashText(const std::string &text);

}  // namespace lakecast
