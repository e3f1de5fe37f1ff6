// embree_device.cpp -- Embree device lifetime and error recording.
#include "geometry/embree_device.h"

#include <embree3/rtcore.h>

#include <stdexcept>
#include <utility>

namespace lakecast {

struct EmbreeDevice::ErrorState {
    RTCError code = RTC_ERROR_NONE;
    std::string message;
};

namespace {

const char *errorName(RTCError e) {
    switch (e) {
        case RTC_ERROR_NONE:
            return "RTC_ERROR_NONE";
        case RTC_ERROR_UNKNOWN:
            return "RTC_ERROR_UNKNOWN";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "RTC_ERROR_INVALID_ARGUMENT";
        case RTC_ERROR_INVALID_OPERATION:
            return "RTC_ERROR_INVALID_OPERATION";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "RTC_ERROR_OUT_OF_MEMORY";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "RTC_ERROR_UNSUPPORTED_CPU";
        case RTC_ERROR_CANCELLED:
            return "RTC_ERROR_CANCELLED";
    }
    return "RTC_ERROR_?";
}

// Runs inside Embree's C frames: record only, never throw. Keeps the first error.
void onError(void *user, RTCError code, const char *str) {
    auto *state = static_cast<EmbreeDevice::ErrorState *>(user);
    if (state->code != RTC_ERROR_NONE) return;
    state->code = code;
    state->message = str ? str : "";
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string &config) : m_error(new ErrorState) {
    m_device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!m_device) {
        const RTCError e = rtcGetDeviceError(nullptr);
        delete m_error;
        m_error = nullptr;
        throw std::runtime_error(std::string("creating the Embree device failed: ") + errorName(e));
    }
    rtcSetDeviceErrorFunction(m_device, onError, m_error);
    throwIfError("creating the Embree device");
}

namespace {

/// Drops our reference to the device. Scenes built on it retain the device and may outlive
/// this object, so first detach the callback from the error record about to be freed:
/// errors raised later through such a scene go to Embree's own per-device error only.
void releaseDevice(RTCDevice device) {
    if (!device) return;
    rtcSetDeviceErrorFunction(device, nullptr, nullptr);
    rtcReleaseDevice(device);
}

}  // namespace

EmbreeDevice::~EmbreeDevice() {
    releaseDevice(m_device);
    delete m_error;
}

EmbreeDevice::EmbreeDevice(EmbreeDevice &&other) noexcept
    : m_device(std::exchange(other.m_device, nullptr)),
      m_error(std::exchange(other.m_error, nullptr)) {}

EmbreeDevice &EmbreeDevice::operator=(EmbreeDevice &&other) noexcept {
    if (this != &other) {
        releaseDevice(m_device);
        delete m_error;
        m_device = std::exchange(other.m_device, nullptr);
        m_error = std::exchange(other.m_error, nullptr);
    }
    return *this;
}

void EmbreeDevice::throwIfError(const char *operation) const {
    if (!m_device || !m_error)
        throw std::runtime_error(std::string(operation) + ": the Embree device was moved from");
    RTCError code = m_error->code;
    std::string msg = m_error->message;
    if (code == RTC_ERROR_NONE) code = rtcGetDeviceError(m_device);
    m_error->code = RTC_ERROR_NONE;
    m_error->message.clear();
    if (code != RTC_ERROR_NONE)
        throw std::runtime_error(std::string(operation) + ": Embree error " + errorName(code) +
                                 (msg.empty() ? "" : ": " + msg));
}

}  // namespace lakecast
