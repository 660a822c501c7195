#pragma once
/// \file read_audio.hpp
/// Speech audio in: any file libsndfile reads (WAV PCM 8/16/24/32-bit and IEEE float, FLAC, OGG
/// Vorbis, AIFF, ...), down-mixed to mono and resampled with libsamplerate to the rate a speech
/// recognizer needs (16 kHz by default). Needs the coart::audio CMake target (libsndfile,
/// libsamplerate); the umbrella header coart/coart.hpp does not include it.
///
/// Shapes: Audio::samples holds one float per sample in [-1, 1], at Audio::rate samples per
/// second; sample i is at time i / rate.
///
/// Bad input is a coart::ParseError naming the file: not audio, truncated (fewer frames than the
/// header states), silent (peak below AudioOptions::silence_peak, e.g. all zeros), shorter
/// than AudioOptions::min_duration or longer than AudioOptions::max_duration (one hour by
/// default: refused from the header before decoding, or as soon as decoding passes it), or not
/// a regular file (a FIFO, a device).
///
/// Example:
///     coart::Audio a = coart::read_audio("speech.flac");      // mono, 16 kHz
///     std::printf("%.2f s\n", a.duration());

#include <coart/core/error.hpp>

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace coart {

/// Mono audio at a fixed sample rate.
struct Audio {
  std::vector<float> samples;  ///< in [-1, 1]
  double rate = 16000;         ///< samples per second
  std::string source;          ///< the file it came from
  std::string format;          ///< e.g. "WAV float32, 48000 Hz, 2 channels"
  double duration() const { return rate > 0 ? static_cast<double>(samples.size()) / rate : 0; }
};

struct AudioOptions {
  double rate = 16000;         ///< resample to this rate; 0 = keep the file's
  double min_duration = 0.1;   ///< seconds; shorter is an error
  double max_duration = 3600;  ///< seconds; longer is an error (memory and time grow with it)
  double silence_peak = 1e-3;  ///< peak |sample| at or below this is "silent" (an error)
  int converter = SRC_SINC_MEDIUM_QUALITY;  ///< libsamplerate converter
};

namespace detail {
inline std::string sndfile_format_name(int format) {
  std::string s;
  switch (format & SF_FORMAT_TYPEMASK) {
    case SF_FORMAT_WAV: s = "WAV"; break;
    case SF_FORMAT_WAVEX: s = "WAV"; break;
    case SF_FORMAT_FLAC: s = "FLAC"; break;
    case SF_FORMAT_OGG: s = "OGG"; break;
    case SF_FORMAT_AIFF: s = "AIFF"; break;
    case SF_FORMAT_AU: s = "AU"; break;
    case SF_FORMAT_RAW: s = "raw"; break;
    default: s = "audio"; break;
  }
  switch (format & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8:
    case SF_FORMAT_PCM_U8: s += " PCM 8-bit"; break;
    case SF_FORMAT_PCM_16: s += " PCM 16-bit"; break;
    case SF_FORMAT_PCM_24: s += " PCM 24-bit"; break;
    case SF_FORMAT_PCM_32: s += " PCM 32-bit"; break;
    case SF_FORMAT_FLOAT: s += " float32"; break;
    case SF_FORMAT_DOUBLE: s += " float64"; break;
    case SF_FORMAT_VORBIS: s += " Vorbis"; break;
    default: break;
  }
  return s;
}

/// libsndfile's reason for an error (sf_strerror) as part of one line of a coart message: white
/// space and control bytes folded to single spaces, no final period, at most 120 characters, so
/// "Error in WAV file. No 'data' chunk marker.\n" reads "error in WAV file. No 'data' chunk
/// marker".
inline std::string sndfile_reason(const char* text) {
  std::string s;
  for (const char* c = text ? text : ""; *c; ++c) {
    const auto u = static_cast<unsigned char>(*c);
    if (u <= ' ' || u == 127) {
      if (!s.empty() && s.back() != ' ') s += ' ';
    } else {
      s += *c;
    }
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '.')) s.pop_back();
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  if (!s.empty() && s[0] >= 'A' && s[0] <= 'Z' && (s.size() < 2 || !(s[1] >= 'A' && s[1] <= 'Z')))
    s[0] = static_cast<char>(s[0] - 'A' + 'a');
  return s.empty() ? "no reason given" : s;
}
}  // namespace detail

/// Resample mono samples from `from` to `to` Hz with libsamplerate.
inline std::vector<float> resample_audio(const std::vector<float>& in, double from, double to,
                                         int converter = SRC_SINC_MEDIUM_QUALITY) {
  if (from == to || in.empty()) return in;
  if (!(from > 0) || !(to > 0)) throw OptionError("resample: sample rates must be positive");
  const double ratio = to / from;
  std::vector<float> out(
      static_cast<std::size_t>(std::ceil(static_cast<double>(in.size()) * ratio)) + 16);
  SRC_DATA d{};
  d.data_in = in.data();
  d.input_frames = static_cast<long>(in.size());
  d.data_out = out.data();
  d.output_frames = static_cast<long>(out.size());
  d.src_ratio = ratio;
  if (int e = src_simple(&d, converter, 1); e != 0)
    throw OptionError("cannot resample " + std::to_string(std::lround(from)) + " Hz audio to " +
                      std::to_string(std::lround(to)) + " Hz (libsamplerate error " +
                      std::to_string(e) + ")");
  out.resize(static_cast<std::size_t>(d.output_frames_gen));
  return out;
}

/// Check what read_audio checks (duration, silence) on samples already in memory.
inline void check_audio(const Audio& a, const AudioOptions& o = {}) {
  const Location where{a.source};
  if (a.duration() < o.min_duration)
    throw ParseError(where, "audio too short: " + std::to_string(a.duration()) + " s (at least " +
                                std::to_string(o.min_duration) + " s needed)");
  float peak = 0;
  for (float v : a.samples) peak = std::max(peak, std::abs(v));
  if (!(peak > o.silence_peak))
    throw ParseError(where, peak == 0 ? std::string("audio is silent (all samples are zero)")
                                      : "audio is silent (peak " + std::to_string(peak) +
                                            " is below " + std::to_string(o.silence_peak) + ")");
}

namespace detail {
/// The error for audio of `seconds`, longer than `max_duration`.
inline ParseError audio_too_long(const std::string& path, double seconds, double max_duration) {
  return ParseError(Location{path}, "audio of " + std::to_string(std::lround(seconds)) +
                                        " s is longer than the limit of " +
                                        std::to_string(std::lround(max_duration)) + " s");
}

/// Decode every frame of the open file `f`, each down-mixed to mono (the mean of its channels);
/// more than `max_duration` seconds is refused as soon as decoding passes it.
inline std::vector<float> read_mono(SNDFILE* f, const SF_INFO& info, const std::string& path,
                                    double max_duration) {
  const double max_frames = max_duration * info.samplerate;
  const auto ch = static_cast<std::size_t>(info.channels);
  std::vector<float> buf(4096 * ch);
  std::vector<float> mono;
  if (info.frames > 0 && info.frames < (sf_count_t(1) << 32))
    mono.reserve(static_cast<std::size_t>(info.frames));
  for (;;) {
    const sf_count_t n = sf_readf_float(f, buf.data(), 4096);
    if (n <= 0) break;
    if (static_cast<double>(mono.size() + static_cast<std::size_t>(n)) > max_frames)
      throw audio_too_long(
          path, static_cast<double>(mono.size() + static_cast<std::size_t>(n)) / info.samplerate,
          max_duration);
    for (sf_count_t i = 0; i < n; ++i) {
      float s = 0;
      for (std::size_t c = 0; c < ch; ++c) s += buf[static_cast<std::size_t>(i) * ch + c];
      mono.push_back(s / static_cast<float>(ch));
    }
  }
  if (sf_error(f) != SF_ERR_NO_ERROR)
    throw ParseError(Location{path},
                     "audio data unreadable: " + detail::sndfile_reason(sf_strerror(f)));
  return mono;
}

/// Whether libsndfile's log of the open file `f` says that its data chunk claims more than the
/// file holds (a line "data : 70990 (should be 35473)").
inline bool sndfile_data_short(SNDFILE* f) {
  std::string log(4096, '\0');
  sf_command(f, SFC_GET_LOG_INFO, log.data(), static_cast<int>(log.size()));
  log.resize(log.find('\0'));
  bool short_data = false;
  for (std::size_t at = log.find("data :"); at != std::string::npos;
       at = log.find("data :", at + 1)) {
    const auto eol = log.find('\n', at);
    if (log.substr(at, eol == std::string::npos ? std::string::npos : eol - at).find("should be") !=
        std::string::npos)
      short_data = true;
  }
  return short_data;
}
}  // namespace detail

/// Read an audio file, down-mix to mono, resample to options.rate. Throws ParseError naming the
/// file for anything that is not usable speech audio.
inline Audio read_audio(const std::string& path, const AudioOptions& options = {}) {
  if (std::error_code ec;
      std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw IoError(Location{path}, "is not a regular file (a directory, a FIFO or a device)");
  SF_INFO info{};
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> f(sf_open(path.c_str(), SFM_READ, &info), sf_close);
  if (!f) {
    const std::string why = detail::sndfile_reason(sf_strerror(nullptr));
    throw ParseError(Location{path}, "not an audio file libsndfile can read (" + why +
                                         "); convert other formats (m4a, mp4, ...) to WAV or FLAC "
                                         "first, e.g. ffmpeg -i IN OUT.wav");
  }
  if (info.channels <= 0 || info.samplerate <= 0)
    throw ParseError(Location{path}, "audio header states " + std::to_string(info.channels) +
                                         " channels at " + std::to_string(info.samplerate) + " Hz");
  Audio a;
  a.source = path;
  a.format = detail::sndfile_format_name(info.format) + ", " + std::to_string(info.samplerate) +
             " Hz, " + std::to_string(info.channels) +
             (info.channels == 1 ? " channel" : " channels");
  if (info.frames != SF_COUNT_MAX &&
      static_cast<double>(info.frames) > options.max_duration * info.samplerate)
    throw detail::audio_too_long(path, static_cast<double>(info.frames) / info.samplerate,
                                 options.max_duration);
  std::vector<float> mono = detail::read_mono(f.get(), info, path, options.max_duration);
  if ((info.frames > 0 && info.frames != SF_COUNT_MAX &&
       static_cast<sf_count_t>(mono.size()) < info.frames) ||
      detail::sndfile_data_short(f.get()))
    throw ParseError(Location{path},
                     "audio is truncated: the header states more samples than the file holds (" +
                         std::to_string(mono.size()) + " read)");
  for (float& v : mono)
    if (!std::isfinite(v)) v = 0;
  a.rate = info.samplerate;
  if (options.rate > 0 && (options.rate > 256 * a.rate || a.rate > 256 * options.rate))
    throw ParseError(Location{path}, "a sample rate of " + std::to_string(info.samplerate) +
                                         " Hz cannot be resampled to " +
                                         std::to_string(std::lround(options.rate)) + " Hz");
  if (options.rate > 0 && options.rate != a.rate) {
    mono = resample_audio(mono, a.rate, options.rate, options.converter);
    a.rate = options.rate;
  }
  a.samples = std::move(mono);
  check_audio(a, options);
  return a;
}

/// Samples as 16-bit PCM (what PocketSphinx consumes), clipped to the range.
inline std::vector<std::int16_t> to_pcm16(const float* s, std::size_t n) {
  std::vector<std::int16_t> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = static_cast<std::int16_t>(std::lround(std::clamp(s[i], -1.0f, 1.0f) * 32767.0f));
  return out;
}

}  // namespace coart
