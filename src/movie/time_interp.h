// time_interp.h -- a movie's frames on the model's time axis, and the field between two steps.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

namespace lakecast {

/// Where one frame sits on the time axis: between steps `a` and `b` (b = a or a + 1) at
/// weight w in [0, 1] (0 = exactly step a, 1 = exactly step b), and the interpolated time
/// coordinate (file units) for the time stamp.
struct FrameTime {
    int a = 0, b = 0;
    double w = 0.0;
    double timeValue = 0.0;
    bool exactStep() const { return w == 0.0 || w == 1.0; }
    int exactIndex() const { return w == 1.0 ? b : a; }
};

std::ostream &operator<<(std::ostream &os, const FrameTime &t);

/// Spreads `frames` frames evenly in time from step `first` to step `last` (inclusive;
/// frame 0 at `first`, the last frame at `last`; one frame sits at `first`). `times` are
/// the steps' time coordinates. When they increase strictly over [first, last] the frames
/// are evenly spaced in model time (uneven steps keep a steady pace), otherwise in step
/// index. Throws lakecast::Error for an empty or reversed range or frames < 1.
std::vector<FrameTime> frameTimes(const std::vector<double> &times, int first, int last,
                                  int frames);

/// The field between two steps at weight w (the movie's temporal interpolation), written to
/// `out` (resized). Per voxel, with a the value of step a and b of step b (NaN = blank):
///   both valid           -> (1 - w) a + w b  (exactly a at w = 0 and b at w = 1),
///   one of them blank    -> the value of the step nearer in time: a if w < 0.5, else b
///                           (blank if that one is the blank one),
///   both blank           -> blank.
/// So a voxel that is wet in only one of the steps appears or vanishes at mid-interval,
/// never as a blend with a value that does not exist, and every step is reproduced exactly.
void blendSteps(const std::vector<float> &a, const std::vector<float> &b, double w,
                std::vector<float> &out);

}  // namespace lakecast
