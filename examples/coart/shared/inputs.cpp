// The inputs of coart learn, sweep and cv: motion + alignment pairs with their ranges (the PCA
// dataset built from them: dataset.cpp; the lag: lag.cpp).
#include "tool.hpp"

#include <CLI/CLI.hpp>

#define COART_DETAIL_INSIDE
#include <coart/io/json.hpp>
#undef COART_DETAIL_INSIDE

#include <coart/io/read.hpp>
#include <coart/io/recording_list.hpp>
#include <coart/prep/rigid_normalize.hpp>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <tuple>

namespace coart::tool {

namespace {
/// The input pairs: --motion and --align, --list, --folder, --raw-landmarks and --range.
void add_recording_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option(
      "--motion", o.motion,
      "Motion file (.json .csv .trc .c3d .ema .est .npy .npz); repeat, one per --align");
  cmd->add_option("--align", o.align, "Alignment of the motion before it (.TextGrid .lab ...)");
  cmd->add_option("--list", o.lists,
                  "A list file of recordings, one a line: MOTION ALIGNMENT [START:END] (paths "
                  "relative to the list); repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--folder", o.folders,
                  "A folder of recordings: each motion file with the alignment of the same stem "
                  "(searched recursively); repeatable")
      ->check(CLI::ExistingDirectory);
  add_raw_landmarks(cmd, o.raw_landmarks);
  cmd->add_option(
      "--range", o.range,
      "START:END seconds of the input pair before it to use (alignment time), e.g. 0:39.9");
}

/// What the dataset is made of: the channels, the lag, the PCA subspace and the normalization.
void add_dataset_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option("--channels", o.channels,
                  "Channel name patterns (default: ARKit mouth channels; expr*,jaw.* for FLAME)")
      ->capture_default_str();
  cmd->add_option("--lag", o.lag,
                  "Motion-behind-audio lag in seconds, or 'auto' (search -0.3..0.3 s)")
      ->capture_default_str();
  cmd->add_option("--dims", o.dims, "PCA dimensions K (default: by --variance)")
      ->check(finite_range(1, 4096));
  cmd->add_option("--variance", o.variance, "PCA variance fraction to cover")
      ->check(finite_range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_option(
         "--normalize", o.normalize,
         "Per-recording normalization: centre each recording on its mean or its rest "
         "pose (the mean over its silences) before learning; auto = mean for marker and "
         "EMA positions (TRC, C3D, MOCHA), none for blendshape weights and face parameters")
      ->check(CLI::IsMember({"auto", "none", "mean", "rest"}))
      ->capture_default_str();
  cmd->add_option("--rigid", o.rigid,
                  "Remove the head's rigid motion from marker and EMA data before learning: none, "
                  "auto (the reference markers found by name: MOCHA's bn and ui coils, head and "
                  "forehead markers), or a comma list of the markers that move with the skull")
      ->capture_default_str();
  cmd->add_flag("--normalize-scale", o.normalize_scale,
                "With --normalize: also scale each channel to the recording's standard deviation");
  cmd->add_flag("--raw-pca", o.raw_pca,
                "Choose the PCA subspace on the raw channels (default: channels of different "
                "units, FLAME's jaw radians and expression coefficients, weigh the same)");
}

/// The learning recipe's fields: the n-gram order, shrinkage, the preset, the dominance blend,
/// the gains, the default articulation and the context keys.
void add_recipe_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option("--order", o.recipe.order, "Highest n-gram order, 2..4")
      ->check(finite_range(model_order_min, model_order_max))
      ->capture_default_str();
  cmd->add_option("--shrink", o.recipe.shrink,
                  "Shrinkage lambda toward parent curves (0 = the paper; default by --preset)")
      ->check(finite_non_negative())
      ->capture_default_str();
  cmd->add_option("--preset", o.preset,
                  "paper: lambda 0 (the paper's curves); best: lambda 5, the best measured "
                  "(docs/evaluation.md). "
                  "An explicit --shrink wins")
      ->check(CLI::IsMember({"paper", "best"}))
      ->capture_default_str();
  cmd->add_option("--blend-shrink", o.recipe.blend_shrink,
                  "Pull of the per-class dominance parameters toward the shared ones (strength / "
                  "class count), for the Cohen-Massaro baseline and the learned dominance blend")
      ->check(finite_non_negative())
      ->capture_default_str();
  cmd->add_option("--dominance", o.recipe.dominance,
                  "What the learned dominance blend learns beyond per-class alpha and theta: a "
                  "comma list of c (exponent per class), auto (c when the training folds say it "
                  "predicts held-out blocks better), timing (target position in the phone), "
                  "undershoot (short phones reach less of their key); 'none' for neither")
      ->capture_default_str();
  cmd->add_flag("--gain-fit,!--no-gain-fit", o.recipe.gain,
                "Scale each method's keys per channel by the gain cross-validation fits (blended "
                "keys keep only part of the motion); off by default: it did not carry to "
                "held-out blocks under coart cv");
  cmd->add_option("--articulation-cost", o.recipe.articulation_cost,
                  "The largest cross-validated RMSE cost the default articulation may add to the "
                  "best fit (0.2 = 20%): where reaching --range-target costs more, it reaches less")
      ->check(finite_range(0, 10))
      ->capture_default_str();
  cmd->add_flag("--context-keys,!--no-context-keys", o.recipe.context,
                "Learn context-dependent key offsets (each phone's key moved by its neighbours, "
                "shrunk by count; kept when cross-validation says they help); on under --preset "
                "best");
  cmd->add_option("--range-target", o.recipe.range_target,
                  "The cross-validated range ratio (std of prediction / std of capture) that "
                  "synthesis's default articulation aims at")
      ->check(finite_range(0.1, 2.0))
      ->capture_default_str();
}
}  // namespace

void add_input_options(CLI::App* cmd, InputOptions& o) {
  o.cmd = cmd;
  add_recording_options(cmd, o);
  add_dataset_options(cmd, o);
  add_recipe_options(cmd, o);
}

namespace {
/// A take whose motion and alignment do not overlap in time gives no samples: refused. One whose
/// overlap is less than half the alignment (within its --range) gets a warning.
void check_overlap(const TakeInput& t, const std::string& motion, const std::string& align) {
  if (t.motion.times.empty() || t.phones.empty()) return;
  const double a0 = std::max(t.phones.start(), t.range_start),
               a1 = std::min(t.phones.end(), t.range_end);
  const double m0 = t.motion.times.front(), m1 = t.motion.times.back();
  const double overlap = std::min(a1, m1) - std::max(a0, m0);
  auto span = [](double a, double b) { return format_number(a) + "-" + format_number(b) + " s"; };
  if (!(overlap > 0))
    throw OptionError(motion + " (" + span(m0, m1) + ") and " + align + " (" + span(a0, a1) +
                      ") do not overlap in time: no samples to learn from");
  if (overlap < 0.5 * (a1 - a0))
    std::fprintf(stderr, "coart: warning: %s covers only %.0f%% of %s (%s)\n", motion.c_str(),
                 100 * overlap / (a1 - a0), align.c_str(), span(a0, a1).c_str());
}

/// The preset's recipe, with the fields given on the command line kept.
void apply_preset(InputOptions& o) {
  const LearnRecipe given = o.recipe;
  o.recipe = learn_recipe(o.preset);
  auto keep = [&](const char* option, auto field) {
    const CLI::Option* opt = o.cmd->get_option_no_throw(option);
    if (opt && opt->count() > 0) o.recipe.*field = given.*field;
  };
  keep("--degree", &LearnRecipe::degree);
  keep("--order", &LearnRecipe::order);
  keep("--shrink", &LearnRecipe::shrink);
  keep("--key-ridge", &LearnRecipe::key_ridge);
  keep("--blend-shrink", &LearnRecipe::blend_shrink);
  keep("--dominance", &LearnRecipe::dominance);
  keep("--gain-fit", &LearnRecipe::gain);
  keep("--range-target", &LearnRecipe::range_target);
  keep("--articulation-cost", &LearnRecipe::articulation_cost);
  keep("--context-keys", &LearnRecipe::context);
}
}  // namespace

std::vector<TakeInput> read_takes(InputOptions& o) {
  apply_preset(o);
  if (o.motion.size() != o.align.size())
    throw OptionError(std::to_string(o.motion.size()) + " --motion files for " +
                      std::to_string(o.align.size()) + " --align files: give them in pairs");
  // --range belongs to the pair given before it: walk the options in command-line order
  std::vector<std::pair<double, double>> ranges(o.motion.size(), {-INFINITY, INFINITY});
  std::size_t pairs = 0, next_range = 0;
  for (const CLI::Option* opt : o.cmd->parse_order()) {
    if (opt->get_name() == "--align") ++pairs;
    if (opt->get_name() == "--range") {
      if (pairs == 0) throw OptionError("--range comes before any --motion/--align pair");
      ranges[pairs - 1] = parse_range(o.range.at(next_range++));
    }
  }
  std::vector<RecordingPaths> inputs;
  for (std::size_t i = 0; i < o.motion.size(); ++i)
    inputs.push_back({o.motion[i], o.align[i], ranges[i].first, ranges[i].second});
  for (const auto& l : o.lists)
    for (auto& r : read_recording_list(l)) inputs.push_back(std::move(r));
  for (const auto& d : o.folders)
    for (auto& r : find_recordings(d)) inputs.push_back(std::move(r));
  if (inputs.empty())
    throw OptionError("no recordings: give --motion/--align pairs, --list or --folder");
  const HeadMotionOptions head = parse_head_motion(o.rigid);
  std::vector<TakeInput> takes;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const RecordingPaths& in = inputs[i];
    progress("reading " + std::to_string(i + 1) + "/" + std::to_string(inputs.size()) + " " +
             in.motion);
    TakeInput t{read_motion_file(in.motion, o.raw_landmarks), read_alignment(in.alignment),
                in.range_start, in.range_end};
    check_overlap(t, in.motion, in.alignment);
    if (head.mode != HeadMotionOptions::Mode::keep) {  // --rigid
      HeadMotionResult h = remove_head_motion(t.motion, head);
      if (h.markers.empty())
        std::fprintf(stderr, "coart: note: %s: no rigid markers found; the head's motion is kept\n",
                     in.motion.c_str());
      t.motion = std::move(h.track);
    }
    takes.push_back(std::move(t));
  }
  if (o.cmd->count("--channels") == 0) o.channels = default_channels(takes.front().motion);
  return takes;
}

Dataset load_inputs(InputOptions& o) { return build_inputs(o, read_takes(o)); }

}  // namespace coart::tool
