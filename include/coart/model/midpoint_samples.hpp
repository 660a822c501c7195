#pragma once
/// \file midpoint_samples.hpp
/// The samples of a phone sequence in motion time: each phone is sampled at its midpoint shifted
/// by the lag (how far the motion trails the alignment). Learning (blend keys, solved keys),
/// evaluation and synthesis all sample phones this way.
///
///     const coart::MidpointSamples s = coart::midpoint_samples(phones, 0.15, piece.times);
///     // s.times[i] = phones.phones[k].mid() + 0.15, inside [times.front(), times.back()]

#include <coart/phone/alignment.hpp>

#include <vector>

namespace coart {

/// A phone's sample time: its midpoint plus `lag` (seconds).
inline double midpoint_sample_time(const TimedPhone& p, double lag) { return p.mid() + lag; }

/// #S samples, in sequence order.
struct MidpointSamples {
  std::vector<double> times;      ///< midpoint + lag, motion time
  std::vector<PhoneId> phones;    ///< the sampled phones' ids
  std::vector<double> durations;  ///< the sampled phones' end - start
};

/// The phones for which `keep(phone)` holds and whose sample time lies inside
/// [frame_times.front(), frame_times.back()] (none when frame_times is empty).
template <class Keep>
MidpointSamples midpoint_samples(const PhoneSequence& phones, double lag,
                                 const std::vector<double>& frame_times, Keep&& keep) {
  MidpointSamples s;
  for (const auto& p : phones.phones) {
    if (!keep(p)) continue;
    const double t = midpoint_sample_time(p, lag);
    if (frame_times.empty() || t < frame_times.front() || t > frame_times.back()) continue;
    s.times.push_back(t);
    s.phones.push_back(p.id);
    s.durations.push_back(p.end - p.start);
  }
  return s;
}

/// Every phone whose sample time lies inside the frames.
inline MidpointSamples midpoint_samples(const PhoneSequence& phones, double lag,
                                        const std::vector<double>& frame_times) {
  return midpoint_samples(phones, lag, frame_times, [](const TimedPhone&) { return true; });
}

}  // namespace coart
