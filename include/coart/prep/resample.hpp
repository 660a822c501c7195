#pragma once
/// \file resample.hpp
/// Resampling a track to a uniform rate by linear interpolation between neighbouring frames
/// (NaN stays NaN where either neighbour is missing). The first output frame is at the first
/// input time; frames run while they stay inside the input span.

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>

namespace coart {

/// `in` at `rate` frames per second (OptionError unless positive and finite).
COART_FUNCTION MotionTrack resample(const MotionTrack& in, double rate);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/resample.cpp>
#endif
