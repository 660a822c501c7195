#pragma once
/// \file normalize.hpp
/// Per-recording normalization. Marker and EMA recordings (TRC, C3D, MOCHA EST) do not share an
/// origin: sensors sit a few millimetres elsewhere and the head rests elsewhere from one session
/// to the next, so a model learned on one recording would score the offset, not the speech, on
/// another. Each recording is centred on its own mean (or its rest pose: the mean over its
/// silence) and, optionally, scaled per channel to its own standard deviation, then put in the
/// frame of the training recordings (their average centre and scale), where the model lives:
///
///     x' = (x - centre_r) / scale_r * scale + centre        per channel, recording r
///
/// Blendshape weights and FLAME parameters share an origin (0 = the neutral face) and are left
/// as they are by default (Centre::automatic: mean for MotionTrack::per_recording_origin tracks,
/// rest for those with MotionTrack::rest_origin: tracked face landmarks).
///
///     coart::RecordingFrame f = coart::recording_frame(track, phones, {coart::Centre::mean});
///     coart::MotionTrack moved = coart::normalize(track, f, model_frame);

#include <coart/core/motion_track.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/core/recording_frame.hpp>
#include <coart/phone/alignment.hpp>

#include <Eigen/Core>

#include <vector>

namespace coart {

struct NormalizeOptions {
  Centre centre = Centre::automatic;
  bool scale = false;  ///< also divide each channel by the recording's standard deviation
};

/// The frame of a recording: its mean over every complete frame (Centre::mean), or over the
/// frames inside its silences (Centre::rest; the mean when it has none). `phones` are in the
/// track's time (only Centre::rest reads them). Throws NumericError when a channel has no
/// value, OptionError when scaling a channel that does not move.
COART_FUNCTION RecordingFrame recording_frame(const MotionTrack& t, const PhoneSequence& phones,
                                              const NormalizeOptions& o);

/// The average of the training recordings' frames: where a model learned on them lives.
COART_FUNCTION RecordingFrame average_frame(const std::vector<RecordingFrame>& frames);

/// The track moved from its own frame `from` into `to`: (x - from.offset) / from.scale *
/// to.scale + to.offset per channel. An empty `from` or `to` returns the track unchanged.
COART_FUNCTION MotionTrack normalize(MotionTrack t, const RecordingFrame& from,
                                     const RecordingFrame& to);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/prep/normalize.cpp>
#endif
