#include "src/movie/time_interp.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/error.h"

namespace lakecast {

std::ostream &operator<<(std::ostream &os, const FrameTime &t) {
    return os << "FrameTime{a=" << t.a << ", b=" << t.b << ", w=" << t.w << ", time=" << t.timeValue
              << "}";
}

std::vector<FrameTime> frameTimes(const std::vector<double> &times, int first, int last,
                                  int frames) {
    const int n = int(times.size());
    if (n < 1) throw Error("movie: the dataset has no time steps");
    if (first < 0 || last >= n || first > last)
        throw Error("--steps: expected A:B with 0 <= A <= B <= " + std::to_string(n - 1) +
                    ", found " + std::to_string(first) + ":" + std::to_string(last));
    if (frames < 1) throw Error("--frames: expected at least 1, found " + std::to_string(frames));

    bool increasing = true;
    for (int t = first; t < last; ++t)
        if (!(times[t + 1] > times[t])) increasing = false;
    // The axis the frames are spread on: model time, or the step index as a fallback
    auto axis = [&](int t) { return increasing ? times[t] : double(t); };

    std::vector<FrameTime> out(frames);
    const double t0 = axis(first), t1 = axis(last);
    int seg = first;  // the step interval [seg, seg + 1] holding the current frame
    for (int f = 0; f < frames; ++f) {
        FrameTime &ft = out[f];
        if (first == last || frames == 1) {
            ft.a = ft.b = first;
            ft.timeValue = times[first];
            continue;
        }
        // Frame times: exact at both ends, evenly spaced between
        double x = f == frames - 1 ? t1 : t0 + (t1 - t0) * double(f) / double(frames - 1);
        x = std::clamp(x, t0, t1);
        while (seg + 1 < last && axis(seg + 1) <= x) ++seg;
        const double xa = axis(seg), xb = axis(seg + 1);
        double w = (x - xa) / (xb - xa);
        w = std::clamp(w, 0.0, 1.0);
        if (w == 1.0 && seg + 1 < last) {  // exactly on an interior step: name it as a
            ++seg;
            w = 0.0;
        }
        ft.a = seg;
        ft.b = seg + 1;
        ft.w = w;
        if (w == 0.0) ft.b = seg;
        ft.timeValue = w == 0.0   ? times[ft.a]
                       : w == 1.0 ? times[ft.b]
                                  : (1.0 - w) * times[seg] + w * times[seg + 1];
    }
    return out;
}

void blendSteps(const std::vector<float> &a, const std::vector<float> &b, double w,
                std::vector<float> &out) {
    const std::size_t n = a.size();
    if (b.size() != n) throw Error("blendSteps: the two steps differ in size");
    out.resize(n);
    if (w <= 0.0) {
        std::copy(a.begin(), a.end(), out.begin());
        return;
    }
    if (w >= 1.0) {
        std::copy(b.begin(), b.end(), out.begin());
        return;
    }
    const float wb = float(w), wa = float(1.0 - w);
    const bool nearA = w < 0.5;
    for (std::size_t i = 0; i < n; ++i) {
        const float va = a[i], vb = b[i];
        const bool okA = va == va, okB = vb == vb;
        if (okA && okB)
            out[i] = wa * va + wb * vb;
        else
            out[i] = nearA ? va : vb;  // the nearer step's value, blank if it is blank
    }
}

}  // namespace lakecast
