// Options shared by the tool's commands: numeric validators, --range, --raw-landmarks,
// --max-frames, --lag, and the articulation options of the commands that synthesize.
#include "tool.hpp"

#include <CLI/CLI.hpp>

#include <coart/core/text.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace coart::tool {

/// "START:END" seconds; either side may be empty (open).
std::pair<double, double> parse_range(const std::string& r) {
  double a, b;
  if (!parse_seconds_range(r, a, b))
    throw OptionError("--range '" + r + "': expected START:END seconds with START < END");
  return {a, b};
}

CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "[" + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& s) -> std::string {
        double v = 0;
        if (!try_parse_double(s, v) || !(v >= lo && v <= hi))
          return "expected a number in " + range + ", not '" + s + "'";
        return {};
      },
      range);
}

CLI::Validator finite_non_negative() {
  return finite_range(0, std::numeric_limits<double>::max()).description(">= 0");
}

void add_max_frames(CLI::App* cmd, SynthJob& job) {
  // a double, so that 1e7 is read as docs/cli.md writes it; then a whole number of frames
  cmd->add_option_function<double>(
         "--max-frames",
         [&job](double v) {
           if (v != std::floor(v))
             throw CLI::ValidationError("--max-frames", "expected a whole number of frames");
           job.max_frames = static_cast<std::size_t>(v);
         },
         "Refuse an animation of more frames (a guard against absurd phone times)")
      ->check(finite_range(1, 1e12))
      ->default_str(std::to_string(job.max_frames));
}

void set_lag(SynthJob& job, const std::string& lag) {
  if (lag == "model")
    job.lag_from_model = true;
  else if (!try_parse_double(lag, job.lag) || std::abs(job.lag) > 5)
    throw OptionError("--lag '" + lag + "': expected seconds (|lag| <= 5) or 'model'");
}

std::function<void()> add_articulation_options(CLI::App* cmd, SynthJob& job) {
  auto art = std::make_shared<std::string>("auto");
  cmd->add_option("--articulation", *art,
                  "Motion about the model's mean face: auto (the model's calibrated default: "
                  "more motion than the best fit, for a small loss in accuracy), fit (the "
                  "RMSE-optimal fit), or a gain G (1 = fit)")
      ->capture_default_str();
  cmd->add_option("--jaw", job.jaw, "Further gain for the jaw channels (jaw*)")
      ->check(finite_range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--lips", job.lips, "Further gain for every other channel")
      ->check(finite_range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--shapes", job.shapes,
                  "Distinct shapes: auto (distinct for the model's ARKit keys), distinct (the "
                  "bundled ARKit bounds: rounded vowels round, F/V tuck the lower lip, open "
                  "vowels open), learned (the keys as learned), or a bounds JSON file")
      ->capture_default_str();
  return [art, &job]() {
    if (*art == "auto")
      job.articulation = -1;
    else if (*art == "fit")
      job.articulation = 1;
    else if (!try_parse_double(*art, job.articulation) || !(job.articulation >= 0) ||
             job.articulation > 10)
      throw OptionError("--articulation '" + *art + "': expected auto, fit or a gain in [0, 10]");
  };
}

void add_raw_landmarks(CLI::App* cmd, bool& raw) {
  cmd->add_flag("--raw-landmarks", raw,
                "Keep the head motion of face landmark tracks (by default each frame is mapped "
                "onto the recording's head by the skull points: docs/formats.md)");
}

}  // namespace coart::tool
