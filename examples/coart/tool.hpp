// The coart tool: its subcommands (commands/, each adds one to the CLI11 app and returns its
// action), the model-type dispatch (models/) and the helpers they share (shared/).
#pragma once

#include <coart/io/write.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/learn/learn_recipe.hpp>
#include <coart/model/visit_model_file.hpp>
#include <coart/model/visit_model_type.hpp>
#include <coart/synth/synthesize.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <csignal>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace CLI {  // CLI/CLI.hpp in the files that add commands, not in every file of the tool
class App;
class Validator;
}  // namespace CLI

namespace coart {
struct SweepRow;
struct LandmarkNormalizeResult;
struct CrossValidateOptions;
struct CrossValidation;
struct ShapeBounds;
}  // namespace coart

namespace coart::tool {

/// A library message in the tool's words: the library names its parameters (EvalOptions::aperture,
/// SpeechOptions::strict, learn_recipe("best"), learn_model()), the tool's users know them as
/// options and commands (coart eval --aperture, --strict, coart learn --preset best, coart learn).
inline std::string in_tool_words(std::string m) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 4> words{{
      {"EvalOptions::aperture", "coart eval --aperture"},
      {"SpeechOptions::strict", "--strict"},
      {"learn_recipe(\"best\")", "coart learn --preset best"},
      {"learn_model()", "coart learn"},
  }};
  for (const auto& [library, tool] : words)
    for (std::size_t at; (at = m.find(library)) != std::string::npos;)
      m.replace(at, library.size(), tool);
  return m;
}

/// A registered subcommand's action, run after parsing; returns the exit code, or -1 when its
/// subcommand was not the one given.
using Action = std::function<int()>;

Action add_inspect(CLI::App& app);
Action add_learn(CLI::App& app);
Action add_sweep(CLI::App& app);
Action add_info(CLI::App& app);
Action add_eval(CLI::App& app);
Action add_cv(CLI::App& app);
Action add_synth(CLI::App& app);
Action add_rig(CLI::App& app);
Action add_say(CLI::App& app);
Action add_report(CLI::App& app);
Action add_align(CLI::App& app);
Action add_animate(CLI::App& app);
Action add_live(CLI::App& app);

/// A motion file: coart::read_motion, and `.npz` (NumPy zip) through libzip when the tool has it.
/// Face landmark tracks come with the head's motion removed (normalize_landmarks; its report in
/// `head` when given) unless `raw_landmarks`.
MotionTrack read_motion_file(const std::string& path, bool raw_landmarks = false,
                             LandmarkNormalizeResult* head = nullptr);
/// A capture's head and eye motion for Live Link Face CSV (--head-motion): an SMPL-X `.npz`
/// (BEAT2) as its head and eye rotations (io/head_rotations.hpp), any other motion file as read.
MotionTrack read_head_motion(const std::string& path);
/// --raw-landmarks: keep the head motion of face landmark tracks.
void add_raw_landmarks(CLI::App* cmd, bool& raw);

/// A numeric option within [lo, hi]. Unlike CLI::Range it refuses NaN, and its message prints the
/// limits short ("1.79769e+308", not 309 digits).
CLI::Validator finite_range(double lo, double hi);
/// A finite number >= 0.
CLI::Validator finite_non_negative();

/// "START:END" seconds (either side may be empty).
std::pair<double, double> parse_range(const std::string& r);

/// The process id of a helper program the tool is running (Festival), or 0: a signal that ends
/// the tool ends it too.
extern volatile std::sig_atomic_t child_process;

/// A private scratch folder: made by mkdtemp (a fresh, unpredictable name, mode 0700) in
/// $TMPDIR, registered with its files' names for remove_output_temporaries() so a signal removes
/// them, and removed with them by the destructor on every other path. Only the names given are
/// expected in it.
class ScratchFolder {
 public:
  explicit ScratchFolder(std::vector<std::string> files);
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder();
  /// The path of `name` inside the folder.
  std::string operator/(const std::string& name) const { return dir_ + "/" + name; }

 private:
  std::string dir_;
  std::vector<int> slots_;
};

/// Text from input files for the terminal, whole: control bytes other than newline and tab
/// (an escape sequence, a carriage return) as \xNN.
std::string terminal_text(std::string_view s);

/// `s` safe in HTML text and attribute values (< > & " escaped).
std::string html_escape(const std::string& s);

/// The extension of `path` in lower case, with its dot (".textgrid"); empty when none.
std::string lower_extension(const std::string& path);

/// Progress on stderr, only when it is a terminal.
void progress(const std::string& message);
void progress_done();

/// Options shared by learn, sweep and cv: the input pairs, channels, lag, PCA, and the learning
/// recipe: --preset picks one (learn_recipe), the options given explicitly override its fields
/// (read_takes applies the preset after parsing).
struct InputOptions {
  std::vector<std::string> motion, align, range;
  std::vector<std::string> lists, folders;      ///< --list files, --folder folders of recordings
  bool raw_landmarks = false;                   ///< --raw-landmarks
  std::string channels = arkit_mouth_channels;  ///< without --channels: by the first motion
  std::string lag = "auto";
  int dims = 0;
  double variance = 0.975;
  bool raw_pca = false;            ///< choose the PCA subspace on raw channels, units not balanced
  std::string normalize = "auto";  ///< per-recording centre: auto, none, mean, rest
  bool normalize_scale = false;    ///< and per-channel scale
  std::string rigid = "none";      ///< rigid head-motion removal: none, auto, or marker names
  std::string preset = "best";
  LearnRecipe recipe = learn_recipe("best");  ///< --degree, --order, --shrink, --key-ridge ...
  CLI::App* cmd = nullptr;
};
void add_input_options(CLI::App* cmd, InputOptions& o);
/// Read the files and build the PCA dataset (progress on stderr); applies the preset.
Dataset load_inputs(InputOptions& o);
/// The two halves of load_inputs: read the input pairs (with their ranges; applies the preset to
/// the recipe's fields not given on the command line), then build.
std::vector<TakeInput> read_takes(InputOptions& o);
Dataset build_inputs(const InputOptions& o, const std::vector<TakeInput>& takes);
/// The dataset options of --channels, --dims, --variance, --raw-pca, --normalize and
/// --normalize-scale.
DatasetOptions dataset_options(const InputOptions& o);
/// The lag: a number, or "auto" (searched on the dataset; returns the search too).
double resolve_lag(const InputOptions& o, const Dataset& ds, nlohmann::json* report);
/// --lag as a number, NaN for "auto"; OptionError for anything else.
double given_lag(const InputOptions& o);

struct LearnJob {
  const Dataset* dataset = nullptr;
  double lag = 0;
  LearnRecipe recipe;  ///< degree, order, lambda; key_ridge != 0: key shapes and blends
  std::string out;
};
/// Learn with the job's degree and order, save, return a summary.
nlohmann::json learn_any(const LearnJob&);
/// Refuse a recipe learn_model would refuse (an unknown --dominance feature), before any work.
void check_recipe(const LearnRecipe& r);
/// coart cv: cross_validate with the recipe's degree and order (progress on stderr).
CrossValidation cross_validate_any(const std::vector<TakeInput>& takes, const LearnRecipe& recipe,
                                   const CrossValidateOptions& o);
/// One row of coart sweep: learn the job's degree and order (sweep_row, no key shapes or
/// blends), with the size of its model file in SweepRow::bytes.
SweepRow sweep_any(const LearnJob&);
/// A model file read once: its bytes, where it came from, and its header's degree and order.
struct ModelJob {
  std::string model_bytes, model_path;
  int degree = 3;
  int max_order = 3;
  /// Read `path` ("" = the bundled default model) and its header.
  void load_model(const std::string& path);
};

struct EvalJob : ModelJob {
  MotionTrack motion;
  PhoneSequence phones;
  std::vector<TakeInput> recordings;  ///< a held-out set (evaluate_set) instead of one motion
  double range_start = -INFINITY, range_end = INFINITY;
  std::string keys = "preset";  ///< data, solved, oracle, or preset (solved when best and present)
  bool paper = false;           ///< paper-faithful planning: no class or pooled back-off
  bool report = false;          ///< add "report": trajectories of report_channels, n-gram curves
  std::vector<std::string> report_channels;
  std::string aperture;  ///< lip aperture expression; "" = by the channel names
  /// Distinct shapes scored beside: auto (the bundled bounds for ARKit channels), distinct,
  /// learned (none), or a bounds JSON file.
  std::string shapes = "auto";
};
/// The colour of a method in every plot of the report (and "truth": the capture's).
std::string method_colour(const std::string& id);
/// The label of a method in eval JSON (its "label", else method_label()), and with "same_as"
/// the other's too: "learned dominance blend = Cohen-Massaro, per-class dominance".
std::string shown_label(const nlohmann::json& methods, const std::string& id);
/// Notes on the methods for a reader: identical methods shown once, and why.
std::vector<std::string> method_notes(const nlohmann::json& eval);
/// The distinct shapes coart eval scores beside (--shapes): auto (the bundled bounds for ARKit
/// `channels`), distinct (the bundled bounds), learned (none), or a bounds JSON file.
std::optional<ShapeBounds> eval_shapes(const std::string& shapes,
                                       const std::vector<std::string>& channels);
/// Evaluate with the model file's order: the JSON of coart eval --json.
nlohmann::json run_eval(const EvalJob& job);
struct SynthJob : ModelJob {
  PhoneSequence phones;
  std::string keys = "model";  ///< model (solved if present), means, or a key-set JSON file
  std::vector<std::pair<std::string, double>> gains;  ///< emphasis per phone or viseme
  double fps = 60;
  std::size_t max_frames = default_max_frames;  ///< --max-frames
  double lag = 0;
  bool lag_from_model = false;
  bool paper = false;
  std::string method = "auto";  ///< ngram, dominance, or auto (dominance under best when present)
  std::string rest = "auto";  ///< silence key: zero (neutral), capture, auto (zero for blendshapes)
  /// Articulation: < 0 = the model's calibrated default for its dominance blend (1 otherwise),
  /// else this gain about the origin; times `jaw` for channels named jaw*, `lips` for the rest.
  double articulation = -1;
  double jaw = 1, lips = 1;
  /// Distinct shapes (synth/shape_bounds.hpp): auto (the bundled bounds for the model's ARKit
  /// keys), distinct (the bundled bounds), learned (none), or a bounds JSON file.
  std::string shapes = "auto";
};
/// --articulation, --jaw, --lips for a command that synthesizes; call the returned function
/// after parsing to fill `job`.
std::function<void()> add_articulation_options(CLI::App* cmd, SynthJob& job);
struct SynthResult {
  Animation animation;
  std::vector<std::string> phones;  ///< the model's phone set (weights refer to it)
  nlohmann::json summary;
  PhoneSequence timed_phones;  ///< the phones synthesized (kept with a .glb's animation)
};
/// How an animation is written: the rig for .glb, the mapping of its targets, viseme weights
/// instead of channels, and the layout of .csv/.json/.tsv/.xml/.dat outputs.
struct OutputOptions {
  std::string rig;         ///< "" = the bundled rig
  std::string target_map;  ///< "" = match by name only
  std::string visemes = "none";
  std::string format = "auto";
  std::string sound_file;  ///< the speech the animation goes with (Rhubarb JSON's soundFile)
  std::string rhubarb_shapes = "GHX";  ///< Rhubarb's extended shapes the character has
  std::string head_motion;         ///< Live Link Face CSV: the capture its head and eyes come from
  double dat_frame_rate = 0;       ///< Rhubarb DAT's frame rate; 0 = not given (24)
  bool dat_preston_blair = false;  ///< Rhubarb DAT with Preston Blair's shape names
};
/// --rig, --target-map, --visemes, --format, --rhubarb-shapes, --dat-frame-rate,
/// --dat-preston-blair and --head-motion for a command that writes animation.
void add_output_options(CLI::App* cmd, OutputOptions& o);
/// Refuse an output name that does not fit the options (the DAT options without a .dat output,
/// --head-motion without Live Link Face CSV), before any work.
void check_output_format(const std::string& path, const OutputOptions& o);
/// Add --max-frames (the longest animation synthesized) to a command that synthesizes.
void add_max_frames(CLI::App* cmd, SynthJob& job);
/// The lag of synth's and live's --lag: seconds (|lag| <= 5) added to the phone midpoints, or
/// "model" for the model's training lag; OptionError for anything else.
void set_lag(SynthJob& job, const std::string& lag);
/// Dispatch on the model file's order and degree; write .csv or .json.
SynthResult run_synth(const SynthJob& job);
/// The key set run_synth plans the n-gram curves with (the job's keys, articulation, distinct
/// shapes, rest and gains), for a stream of the model's phones (coart live).
KeySet planned_key_set(const ModelInfo& info, const SynthJob& job);
/// .csv, .json, .tsv, .xml, .dat or .glb as `o` says, as one of several outputs written together;
/// prints the rig's targeting report on stderr; returns what the summary adds ("rig", "visemes").
nlohmann::json write_animation(OutputSet& out, const std::string& path, const SynthResult& r,
                               const OutputOptions& o);
/// What a summary says was written: "N channels", "15 Oculus visemes" or "N mouth cues".
std::string written_what(const nlohmann::json& summary);
/// A file of the bundled default assets (examples/assets).
std::string default_asset(const std::string& name);
/// Describe a model file (the JSON of `coart info --json`).
nlohmann::json info_any(const ModelJob& job);

}  // namespace coart::tool
