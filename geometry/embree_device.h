// embree_device.h -- owns one Embree device; embree3/rtcore.h stays in the .cpp.
#pragma once

#include <string>

struct RTCDeviceTy;

namespace lakecast {

/// Move-only owner of an Embree device. Embree's error callback only records the error;
/// throwIfError() turns it into an exception at a point of our choosing. A ShellScene
/// retains the device and may outlive this object: the destructor detaches the callback
/// from the error record before freeing it, so the device never calls into freed memory.
class EmbreeDevice {
  public:
    /// Creates the device and installs the error callback. Throws std::runtime_error.
    explicit EmbreeDevice(const std::string &config = {});
    ~EmbreeDevice();
    EmbreeDevice(EmbreeDevice &&other) noexcept;
    EmbreeDevice &operator=(EmbreeDevice &&other) noexcept;
    EmbreeDevice(const EmbreeDevice &) = delete;
    EmbreeDevice &operator=(const EmbreeDevice &) = delete;

    RTCDeviceTy *handle() const { return m_device; }
    /// Throws std::runtime_error if Embree reported an error since the last check
    /// (the message names `operation`, the error code and Embree's text), then clears it.
    void throwIfError(const char *operation) const;

    struct ErrorState;

  private:
    RTCDeviceTy *m_device = nullptr;
    ErrorState *m_error = nullptr;  // heap-allocated so moves keep the callback pointer valid
};

}  // namespace lakecast
