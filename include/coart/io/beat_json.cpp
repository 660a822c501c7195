// The bodies of coart/io/beat_json.hpp (core/precompiled.hpp).
#include <coart/io/beat_json.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/text.hpp>
#undef COART_DETAIL_INSIDE

#include <nlohmann/json.hpp>

#include <fstream>

namespace coart {

namespace detail {
class BeatSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit BeatSax(std::string source) : src_(std::move(source)) {}
  std::vector<std::string> names;
  std::vector<double> times, values;
  std::size_t frames = 0;
  bool saw_names = false, saw_frames = false;
  std::string error;
  std::size_t error_byte = 0;

  bool null() override { return scalar(std::nan("")); }
  bool boolean(bool) override { return scalar(0, true); }
  bool number_integer(number_integer_t v) override { return scalar(static_cast<double>(v)); }
  bool number_unsigned(number_unsigned_t v) override { return scalar(static_cast<double>(v)); }
  bool number_float(number_float_t v, const string_t&) override { return scalar(v); }
  bool binary(binary_t&) override { return scalar(0, true); }
  bool string(string_t& s) override {
    if (state_ == in_names && depth_ == 2) {
      names.push_back(s);
      return true;
    }
    if (expect_value_) return fail("expected a number for \"" + key_ + "\", found a string");
    return true;
  }
  bool start_object(std::size_t) override {
    ++depth_;
    if (depth_ == 1) return true;
    if (state_ == in_frames && depth_ == 3) {
      frame_weights_ = 0;
      frame_time_ = std::nan("");
      return true;
    }
    if (expect_value_ && depth_ <= 4)
      return fail("expected a number for \"" + key_ + "\", found an object");
    return true;
  }
  bool end_object() override {
    if (state_ == in_frames && depth_ == 3) {
      if (frame_weights_ != names.size())
        return fail("frame " + std::to_string(frames) + " has " + std::to_string(frame_weights_) +
                    " weights for " + std::to_string(names.size()) + " names");
      if (!std::isfinite(frame_time_))
        return fail("frame " + std::to_string(frames) + " has no numeric \"time\"");
      times.push_back(frame_time_);
      ++frames;
    }
    --depth_;
    return true;
  }
  bool start_array(std::size_t) override {
    ++depth_;
    if (depth_ == 2 && key_ == "names") {
      if (saw_names) return fail("a second \"names\" array");
      state_ = in_names;
      saw_names = true;
    } else if (depth_ == 2 && key_ == "frames") {
      if (!saw_names) return fail("\"frames\" comes before \"names\"");
      if (saw_frames) return fail("a second \"frames\" array");
      state_ = in_frames;
      saw_frames = true;
    } else if (state_ == in_frames && depth_ == 4 && key_ == "weights") {
      in_weights_ = true;
    }
    return true;
  }
  bool end_array() override {
    if (depth_ == 2) state_ = top;
    if (depth_ == 4) in_weights_ = false;
    --depth_;
    return true;
  }
  bool key(string_t& k) override {
    key_ = k;
    expect_value_ = state_ == in_frames && depth_ == 3 && k == "time";
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& ex) override {
    std::string what = ex.what();
    if (auto p = what.find("syntax error"); p != std::string::npos) what = what.substr(p);
    error = "invalid JSON: " + what;
    error_byte = position;
    return false;
  }

 private:
  enum State { top, in_names, in_frames } state_ = top;
  int depth_ = 0;
  bool in_weights_ = false, expect_value_ = false;
  std::string key_;
  std::size_t frame_weights_ = 0;
  double frame_time_ = 0;
  std::string src_;

  bool scalar(double v, bool not_number = false) {
    if (state_ == in_frames && in_weights_ && depth_ == 4) {
      if (not_number) return fail("frame " + std::to_string(frames) + ": weights must be numbers");
      if (!std::isfinite(v))
        return fail("frame " + std::to_string(frames) + ": weight " +
                    std::to_string(frame_weights_) + " is not a finite number");
      if (frame_weights_ >= names.size())
        return fail("frame " + std::to_string(frames) + " has more weights than the " +
                    std::to_string(names.size()) + " names");
      values.push_back(v);
      ++frame_weights_;
    } else if (expect_value_ && depth_ == 3) {
      if (not_number || !std::isfinite(v))
        return fail("frame " + std::to_string(frames) + ": \"time\" must be a finite number");
      frame_time_ = v;
      expect_value_ = false;
    } else if (state_ == in_names && depth_ == 2) {
      return fail("\"names\" must hold strings");
    }
    return true;
  }
  bool fail(std::string message) {
    error = std::move(message);
    return false;
  }
};
}  // namespace detail

namespace detail {
template <class Input>
MotionTrack beat_json_from(Input&& input, const std::string& source) {
  detail::BeatSax sax(source);
  const bool ok = nlohmann::json::sax_parse(std::forward<Input>(input), &sax);
  if (!ok || !sax.error.empty()) {
    if (sax.error_byte > 0)
      throw ParseError(Location::at_byte(source, sax.error_byte - 1), sax.error);
    throw ParseError(Location{source}, sax.error.empty() ? "invalid BEAT JSON" : sax.error);
  }
  if (!sax.saw_names)
    throw ParseError(Location{source}, "no \"names\" array: not a BEAT JSON file");
  if (!sax.saw_frames)
    throw ParseError(Location{source}, "no \"frames\" array: not a BEAT JSON file");
  MotionTrack t;
  t.source = source;
  t.format = "BEAT JSON";
  t.channels = std::move(sax.names);
  t.times = std::move(sax.times);
  const auto n = static_cast<Eigen::Index>(sax.frames),
             c = static_cast<Eigen::Index>(t.channels.size());
  if (sax.values.size() != sax.frames * t.channels.size())
    throw ParseError(Location{source}, std::to_string(sax.values.size()) + " weights for " +
                                           std::to_string(sax.frames) + " frames of " +
                                           std::to_string(t.channels.size()) + " names");
  t.values =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          sax.values.data(), n, c);
  t.rate = MotionTrack::estimate_rate(t.times);
  t.validate();
  return t;
}
}  // namespace detail

COART_FUNCTION_BODY
MotionTrack parse_beat_json(std::string_view text, const std::string& source) {
  return detail::beat_json_from(text, source);
}

COART_FUNCTION_BODY
MotionTrack read_beat_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(Location{path}, "cannot open for reading");
  return detail::beat_json_from(in, path);
}
}  // namespace coart
