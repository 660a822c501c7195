// coart live: speech as it comes (raw 16 kHz PCM on standard input, or a file played in real time)
// -> phones recognized as they become final (PocketSphinx, no transcript) -> the model's frames
// written as soon as they are final, one line each (JSON lines or Live Link Face CSV).
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/audio/live.hpp>
#include <coart/audio/read_audio.hpp>
#include <coart/core/text.hpp>
#include <coart/io/live_link_csv.hpp>
#include <coart/io/read.hpp>
#include <coart/model/visit_model_file.hpp>
#include <coart/phone/compare.hpp>

#include <sndfile.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace coart::tool {

namespace {
using Clock = std::chrono::steady_clock;

constexpr double live_rate = 16000;

/// Audio from standard input: raw PCM (16-bit signed little-endian, mono, 16 kHz), or a WAV of
/// 16 kHz mono, read by libsndfile as it streams in (any sample format it decodes). Anything
/// else (a WAV of another rate or channel count, FLAC, OGG, MP3, text, a terminal) is refused
/// before any output, naming what it is.
class StdinPcm {
 public:
  /// Read the first bytes and check them.
  StdinPcm() {
    if (::isatty(STDIN_FILENO))
      throw IoError(Location{"standard input"},
                    "is a terminal: pipe raw 16 kHz mono 16-bit PCM into it (e.g. `arecord -f "
                    "S16_LE -r 16000 -c 1 | coart live -`), or play a file with --play FILE");
    fill(12);
    if (pending_.empty())
      throw IoError(Location{"standard input"},
                    "no audio (expected raw 16 kHz mono 16-bit little-endian PCM)");
    if (starts("RIFF") && pending_.size() >= 12 && pending_.compare(8, 4, "WAVE") == 0) {
      open_wav();
      return;
    }
    const char* what = starts("fLaC")   ? "FLAC audio"
                       : starts("OggS") ? "OGG audio"
                       : starts("ID3") || (pending_.size() >= 2 &&
                                           static_cast<unsigned char>(pending_[0]) == 0xFF &&
                                           (static_cast<unsigned char>(pending_[1]) & 0xE0) == 0xE0)
                           ? "MP3 audio"
                       : starts("FORM") ? "AIFF audio"
                                        : nullptr;
    if (what)
      throw IoError(
          Location{"standard input"},
          std::string(what) +
              ", not raw PCM: play the file with --play FILE, or decode it to raw "
              "16 kHz mono 16-bit PCM (e.g. `ffmpeg -i FILE -f s16le -ar 16000 -ac 1 -`)");
    fill(64);
    bool text = pending_.size() >= 16;
    for (unsigned char c : pending_)
      if (!(c == '\n' || c == '\r' || c == '\t' || (c >= 0x20 && c < 0x7F))) text = false;
    if (text)
      throw IoError(Location{"standard input"},
                    "text, not audio (expected raw 16 kHz mono 16-bit little-endian PCM)");
  }

  StdinPcm(const StdinPcm&) = delete;  // libsndfile holds its address
  StdinPcm& operator=(const StdinPcm&) = delete;

  /// The next chunk of at most `n` samples (fewer only at the end); false at the end.
  bool next(std::vector<float>& chunk, std::size_t n) {
    if (wav_) {
      chunk.resize(n);
      const sf_count_t got = sf_read_float(wav_.get(), chunk.data(), static_cast<sf_count_t>(n));
      if (got <= 0 && sf_error(wav_.get()) != SF_ERR_NO_ERROR)
        throw IoError(Location{"standard input"},
                      "WAV audio unreadable: " + detail::sndfile_reason(sf_strerror(wav_.get())));
      chunk.resize(static_cast<std::size_t>(std::max<sf_count_t>(got, 0)));
      return got > 0;
    }
    fill(2 * n);
    const std::size_t samples = std::min(n, pending_.size() / 2);
    if (samples == 0) {
      if (!pending_.empty() && !odd_told_) {
        std::fprintf(stderr, "coart: note: standard input ended inside a sample (an odd byte)\n");
        odd_told_ = true;
      }
      return false;
    }
    chunk.resize(samples);
    for (std::size_t i = 0; i < samples; ++i) {
      const auto lo = static_cast<unsigned char>(pending_[2 * i]);
      const auto hi = static_cast<unsigned char>(pending_[2 * i + 1]);
      const auto v = static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
      chunk[i] = static_cast<float>(v) / 32768.0f;
    }
    pending_.erase(0, 2 * samples);
    return true;
  }

 private:
  bool starts(const char* magic) const { return pending_.rfind(magic, 0) == 0; }

  /// Read until `bytes` are pending or the input ends.
  void fill(std::size_t bytes) {
    char buf[4096];
    while (!eof_ && pending_.size() < bytes) {
      const ssize_t got = ::read(STDIN_FILENO, buf, std::min(sizeof buf, bytes - pending_.size()));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0)
        throw IoError(Location{"standard input"},
                      std::string("cannot read: ") + std::strerror(errno));
      if (got == 0) eof_ = true;
      pending_.append(buf, static_cast<std::size_t>(got));
    }
  }

  // libsndfile reads the WAV through these, as a file of unknown length whose bytes arrive as it
  // asks: `pending_` holds them from `base_` (the stream's offset of pending_[0]) on. A seek far
  // past what has arrived (libsndfile looks for chunks after the audio) fails, so that opening
  // never waits for the whole stream; once open, what it has read is dropped as it goes.
  static sf_count_t vio_length(void*) { return sf_count_t(1) << 40; }
  static sf_count_t vio_tell(void* self) { return static_cast<StdinPcm*>(self)->pos_; }
  static sf_count_t vio_seek(sf_count_t offset, int whence, void* self) {
    auto& s = *static_cast<StdinPcm*>(self);
    const sf_count_t to = whence == SEEK_SET ? offset : whence == SEEK_CUR ? s.pos_ + offset : -1;
    const auto end = s.base_ + static_cast<sf_count_t>(s.pending_.size());
    if (to < s.base_ || to > end + 65536) return -1;
    s.fill(static_cast<std::size_t>(to - s.base_));
    s.pos_ = std::min(to, s.base_ + static_cast<sf_count_t>(s.pending_.size()));
    return s.pos_;
  }
  static sf_count_t vio_read(void* out, sf_count_t count, void* self) {
    auto& s = *static_cast<StdinPcm*>(self);
    if (s.opened_) {  // streaming: keep nothing behind the read position
      s.pending_.erase(0, static_cast<std::size_t>(s.pos_ - s.base_));
      s.base_ = s.pos_;
    }
    const auto at = static_cast<std::size_t>(s.pos_ - s.base_);
    s.fill(at + static_cast<std::size_t>(count));
    const std::size_t n = std::min(static_cast<std::size_t>(count),
                                   s.pending_.size() - std::min(at, s.pending_.size()));
    if (n > 0) std::memcpy(out, s.pending_.data() + at, n);
    s.pos_ += static_cast<sf_count_t>(n);
    return static_cast<sf_count_t>(n);
  }

  /// Open the WAV with libsndfile: it must be 16 kHz mono, with audio in it.
  void open_wav() {
    SF_VIRTUAL_IO io{vio_length, vio_seek, vio_read, nullptr, vio_tell};
    SF_INFO info{};
    wav_.reset(sf_open_virtual(&io, SFM_READ, &info, this));
    if (!wav_)
      throw IoError(Location{"standard input"}, "a WAV header libsndfile cannot read: " +
                                                    detail::sndfile_reason(sf_strerror(nullptr)));
    opened_ = true;
    if (info.samplerate != 16000 || info.channels != 1)
      throw IoError(Location{"standard input"},
                    detail::sndfile_format_name(info.format) + ", " +
                        std::to_string(info.samplerate) + " Hz, " + std::to_string(info.channels) +
                        (info.channels == 1 ? " channel" : " channels") +
                        ": `coart live -` reads 16 kHz mono; play the file with --play FILE (any "
                        "rate, any channels)");
    if (info.frames == 0)
      throw IoError(Location{"standard input"},
                    "a WAV header whose audio is empty (a data chunk of 0 bytes, as some programs "
                    "write when they stream): pipe raw PCM instead, the header cut off (e.g. "
                    "`tail -c +45`)");
  }

  std::string pending_;
  bool eof_ = false, odd_told_ = false;
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> wav_{nullptr, sf_close};
  sf_count_t base_ = 0, pos_ = 0;
  bool opened_ = false;
};

/// When each chunk of audio arrived, to find when the sample at a frame's time came in.
class Arrivals {
 public:
  void add(std::size_t end_sample, Clock::time_point at) { chunks_.push_back({end_sample, at}); }
  /// The wall time the sample at `t` seconds arrived (frames ask in increasing time).
  Clock::time_point of(double t) {
    const auto sample = static_cast<std::size_t>(std::max(0.0, std::floor(t * live_rate + 1e-6)));
    while (next_ + 1 < chunks_.size() && chunks_[next_].end <= sample) ++next_;
    return chunks_[next_].at;
  }

 private:
  struct Chunk {
    std::size_t end;  ///< one past its last sample
    Clock::time_point at;
  };
  std::vector<Chunk> chunks_;
  std::size_t next_ = 0;
};

struct LiveJob : SynthJob {
  std::string model;  ///< "" = the bundled model
  std::string input, play;
  std::string format = "json";
  bool fast = false, latency = false, triphones = false;
  std::string compare;  ///< a reference alignment of the audio: the phone error rate on exit
  double chunk = 0.01;  ///< seconds of audio a read
  LiveOptions live;
};

/// Write one line to standard output now.
void put_line(const std::string& line) {
  if (std::fwrite(line.data(), 1, line.size(), stdout) != line.size() || std::fflush(stdout) != 0)
    throw IoError(Location{"standard output"},
                  std::string("cannot write: ") + (errno ? std::strerror(errno) : "write failed"));
}

/// The frames of a live run, each written as one line as soon as it comes (put_line): JSON lines
/// after a header line of the rate and channels, or Live Link Face CSV after its header; each
/// frame's latency from the arrival of its audio measured.
class FrameLines {
 public:
  FrameLines(const LiveJob& job, const KeySet& keys, double fps, Arrivals& arrivals)
      : channels_(keys.channels), fps_(fps), arrivals_(arrivals) {
    if (job.format != "livelink") return;
    std::vector<std::string> dropped;
    rows_ = std::make_unique<LiveLinkFaceRows>(keys.channels, job.model_path, 60, &dropped);
    if (!dropped.empty())
      std::fprintf(stderr, "coart: note: %zu channels are no Live Link Face column\n",
                   dropped.size());
  }

  void operator()(double t, const Eigen::VectorXd& f) {
    line_.clear();
    if (!header_) {
      header_ = true;
      if (rows_) {
        line_ = rows_->header();
      } else {
        nlohmann::json h{{"rate", fps_}, {"channels", channels_}};
        line_ = h.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
      }
    }
    if (rows_)
      rows_->append_row(
          line_, t, [&](Eigen::Index c) { return f[c]; }, frame_);
    else
      append_json_line(t, f);
    put_line(line_);
    ++frame_;
    latency_.add(std::chrono::duration<double>(Clock::now() - arrivals_.of(t)).count());
  }

  const LatencyStats& latency() const { return latency_; }

 private:
  /// {"time":T,"values":[...]} and a newline.
  void append_json_line(double t, const Eigen::VectorXd& f) {
    line_ += "{\"time\":";
    detail::append_number(line_, t);
    line_ += ",\"values\":[";
    for (Eigen::Index c = 0; c < f.size(); ++c) {
      if (c) line_ += ',';
      // as the JSON files: a blend's far tail (3e-25) is 0
      const double v = f[c];
      detail::append_number(line_, std::isfinite(v) && std::abs(v) >= 1e-6 ? v : 0.0);
    }
    line_ += "]}\n";
  }

  const std::vector<std::string>& channels_;
  double fps_;
  Arrivals& arrivals_;
  std::unique_ptr<LiveLinkFaceRows> rows_;
  LatencyStats latency_;
  std::string line_;
  bool header_ = false;
  std::size_t frame_ = 0;
};

/// The live options of the job, with the model's training lag for --lag model.
LiveOptions live_options(const LiveJob& job, double model_lag) {
  LiveOptions lo = job.live;
  lo.speech.stream_ci_phones = !job.triphones;
  lo.fps = job.fps;
  lo.sample_lag = job.lag_from_model ? model_lag : job.lag;
  return lo;
}

/// Feed the audio to `live` a chunk at a time: standard input (`in`) as it arrives, or the
/// recording `played` at the pace it plays (as fast as it is processed with --fast), each
/// chunk's arrival noted. Returns the samples fed.
template <class M>
std::size_t feed_live(const LiveJob& job, StdinPcm* in, const Audio& played, LiveAnimator<M>& live,
                      Arrivals& arrivals, FrameLines& lines) {
  const auto chunk = static_cast<std::size_t>(std::max(1.0, std::round(job.chunk * live_rate)));
  std::vector<float> samples;
  std::size_t fed = 0;
  const Clock::time_point start = Clock::now();
  if (in) {
    while (in->next(samples, chunk)) {
      fed += samples.size();
      arrivals.add(fed, Clock::now());
      live.feed(samples.data(), samples.size(), lines);
    }
    return fed;
  }
  for (std::size_t at = 0; at < played.samples.size(); at += chunk) {
    const std::size_t n = std::min(chunk, played.samples.size() - at);
    fed = at + n;
    if (!job.fast)  // the chunk's last sample plays at its time
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<Clock::duration>(
                      std::chrono::duration<double>(static_cast<double>(fed) / live_rate)));
    arrivals.add(fed, Clock::now());
    live.feed(played.samples.data() + at, n, lines);
  }
  return fed;
}

/// On exit, on stderr: the latency (--latency) and the phones against the reference (--compare).
template <class M>
void report_live(const LiveJob& job, const LiveAnimator<M>& live, const LatencyStats& latency,
                 double fps, const std::optional<PhoneSequence>& reference) {
  if (job.latency) {
    std::fprintf(stderr,
                 "coart live: %zu frames at %g fps, %zu phones, %.2f s of audio; latency (audio "
                 "in to frame out) median %.3f s, 95th percentile %.3f s, max %.3f s%s\n",
                 latency.size(), fps, live.phones().size(), live.fed(), latency.median(),
                 latency.quantile(0.95), latency.max(),
                 job.fast ? " (--fast: not paced, not real time)" : "");
  }
  if (reference) {
    PhoneSequence streamed;
    streamed.phones = live.phones();
    const AlignmentComparison c = compare_alignments(*reference, streamed);
    std::fprintf(stderr,
                 "coart live: against %s: phone error rate %.1f%% (%zu reference phones), "
                 "%zu boundaries of matched phones: median %.1f ms, %.1f%% within 50 ms\n",
                 job.compare.c_str(), 100 * c.phone_error_rate(), c.reference_phones,
                 c.errors.size(), 1e3 * c.median(), 100 * c.within(0.05));
  }
}

int run_live(LiveJob& job) {
  // the audio: checked (and a file read) before any output
  std::unique_ptr<StdinPcm> in;
  Audio played;
  if (!job.play.empty()) {
    played = read_audio(job.play);
  } else {
    in = std::make_unique<StdinPcm>();
  }
  std::optional<PhoneSequence> reference;
  if (!job.compare.empty()) reference = read_alignment(job.compare);
  job.load_model(job.model);
  return visit_model_file(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    require_phone_set(m.info.phones, PhoneSet::arpabet(), "ARPAbet", Location{job.model_path});
    const KeySet keys = planned_key_set(m.info, job);
    const LiveOptions lo = live_options(job, m.info.lag);
    LiveAnimator<M> live(m, keys, lo);
    Arrivals arrivals;
    FrameLines lines(job, keys, lo.fps, arrivals);
    if (feed_live(job, in.get(), played, live, arrivals, lines) == 0)
      throw IoError(Location{"standard input"},
                    "no audio (expected raw 16 kHz mono 16-bit little-endian PCM)");
    live.finish(lines);
    report_live(job, live, lines.latency(), lo.fps, reference);
    return 0;
  });
}
}  // namespace

Action add_live(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "live",
      "Animate speech as it comes: raw 16 kHz PCM on standard input (or a file played in real "
      "time), phones recognized without a transcript, each frame written as soon as it is ready");
  auto job = std::make_shared<LiveJob>();
  auto lag = std::make_shared<std::string>("0");
  auto* input =
      cmd->add_option("input", job->input,
                      "'-': raw PCM on standard input, 16-bit signed little-endian, mono, 16 kHz "
                      "(a WAV header of that format is skipped)");
  auto* play = cmd->add_option("--play", job->play,
                               "Play this recording in real time instead (any format and rate "
                               "libsndfile reads)")
                   ->check(CLI::ExistingFile)
                   ->excludes(input);
  input->excludes(play);
  cmd->add_flag("--fast", job->fast, "With --play: feed the recording as fast as it is processed");
  cmd->add_option("--format", job->format,
                  "json: JSON lines (a header line with the channels, then {\"time\", \"values\"} "
                  "a frame); livelink: Live Link Face CSV lines")
      ->check(CLI::IsMember({"json", "livelink"}))
      ->capture_default_str();
  cmd->add_option("--model", job->model, "Model file (.coart; default: the bundled model)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--keys", job->keys, "Key shapes: model, means, or a key-set JSON file")
      ->capture_default_str();
  cmd->add_option("--fps", job->fps, "Frames per second")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--lag", *lag,
                  "Seconds added to the phone midpoints, or 'model' for the model's training lag")
      ->capture_default_str();
  cmd->add_option("--recognizer-lag", job->live.lag,
                  "Seconds a recognized phone must end before the audio fed to be final (less: "
                  "sooner, but more phones the recognizer would have revised)")
      ->check(finite_range(0.0, 5.0))
      ->capture_default_str();
  cmd->add_option("--lookahead", job->live.max_lookahead,
                  "Phone samples the planner may wait past the settled one before it commits its "
                  "best curves (0: unbounded, the offline result, unbounded latency)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  cmd->add_flag("--triphones", job->triphones,
                "Recognize with the triphone models (about three times slower than real "
                "time, and streamed no better: for comparisons, with --play --fast)");
  cmd->add_option("--compare", job->compare,
                  "A reference alignment of the audio (TextGrid, .lab): on exit, print the "
                  "phone error rate of the phones streamed on standard error")
      ->check(CLI::ExistingFile);
  cmd->add_option("--chunk", job->chunk, "Seconds of audio read at a time")
      ->check(finite_range(0.001, 1.0))
      ->capture_default_str();
  cmd->add_flag("--latency", job->latency,
                "On exit, print the latency from audio in to frame out (median, 95th percentile, "
                "max) on standard error");
  return [=]() {
    if (!cmd->parsed()) return -1;
    if (job->play.empty() && job->input != "-")
      throw OptionError(job->input.empty()
                            ? "live: give '-' (raw PCM on standard input) or --play FILE"
                            : "live: '" + job->input +
                                  "': give '-' for standard input, or --play FILE for a file");
    if (job->fast && job->play.empty())
      throw OptionError("live: --fast is for --play FILE (standard input comes at its own pace)");
    set_lag(*job, *lag);
    return run_live(*job);
  };
}

}  // namespace coart::tool
