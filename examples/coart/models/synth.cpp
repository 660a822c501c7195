// `coart synth` for every model type: the tool's functions that take a model type are one a source
// (models/learn.cpp, models/eval.cpp, models/synth.cpp), so that they build in parallel and the
// types of one function share their instantiations. visit_model_type / visit_model_file pick the
// type at run time; the library's own functions come compiled from coart::precompiled, what is
// instantiated here is the tool's glue.
#include "tool.hpp"

#include <coart/app/recommended.hpp>
#include <coart/synth/context_overrides.hpp>

#include <coart/io/key_set_json.hpp>
#include <coart/io/shape_bounds_json.hpp>
#include <coart/model/visit_model_file.hpp>
#include <coart/synth/synthesize.hpp>

namespace coart::tool {
namespace {
/// What the job fixes of the synthesis settings (the rest recommended() decides).
SynthRequest synth_request(const SynthJob& job) {
  SynthRequest request;
  request.paper = job.paper;
  if (job.method != "auto")
    request.method = job.method == "ngram" ? SynthMethod::ngram : SynthMethod::dominance;
  request.keys = job.keys == "model" || job.keys == "solved" ? SynthRequest::Keys::model
                 : job.keys == "means"                       ? SynthRequest::Keys::means
                                                             : SynthRequest::Keys::other;
  return request;
}

/// The key set synthesis uses: the job's keys (the model's, solved or means, or a key-set JSON
/// file), articulated, clamped into distinct shapes, the rest at zero for blendshapes, with the
/// job's gains, as `rec` (recommended() for the job) says where the job does not.
struct SynthKeys {
  KeySetFile keys;
  double articulation = 1;
  Eigen::VectorXd gain;  ///< the articulation gain of each channel; empty when all 1
  std::string shapes;
  ShapeBoundsReport bounded;
};
SynthKeys synth_keys(const ModelInfo& info, const SynthJob& job, const SynthSettings& rec) {
  SynthKeys r;
  KeySetFile& keys = r.keys;
  if (synth_request(job).keys != SynthRequest::Keys::other)
    keys.key_set = KeySet::from_model(info, rec.keys, rec.dominance ? "dominance" : "");
  else
    keys = read_key_set_json(job.keys, info);
  const double art = job.articulation >= 0 ? job.articulation : rec.articulation;
  r.articulation = art;
  if (art != 1 || job.jaw != 1 || job.lips != 1) {
    r.gain.resize(static_cast<Eigen::Index>(keys.key_set.channels.size()));
    for (std::size_t c = 0; c < keys.key_set.channels.size(); ++c)
      r.gain[static_cast<Eigen::Index>(c)] =
          art * (starts_with_ci(keys.key_set.channels[c], "jaw") ? job.jaw : job.lips);
    keys.key_set.articulate(r.gain);
  }
  // distinct shapes: each key clamped into its bounds after articulation
  r.shapes = job.shapes != "auto" ? job.shapes : rec.distinct_shapes ? "distinct" : "learned";
  if (r.shapes != "learned") {
    const ShapeBounds b = read_shape_bounds_json(
        r.shapes == "distinct" ? default_asset("distinct-shapes.json") : r.shapes);
    r.bounded = apply_shape_bounds(keys.key_set, b, info);
  }
  if (job.rest == "zero" || (job.rest == "auto" && rec.zero_rest)) {
    // silence holds the rig's neutral, not the capture's rest
    keys.key_set.set_rest(Eigen::VectorXd::Zero(keys.key_set.phone_keys.cols()));
  }
  for (const auto& [name, gain] : job.gains) try {
      keys.key_set.set_gain(name, gain, info);
    } catch (const OptionError& e) {
      throw OptionError("--gain " + std::string(e.what()).substr(7));
    }
  return r;
}
}  // namespace

KeySet planned_key_set(const ModelInfo& info, const SynthJob& job) {
  SynthRequest request = synth_request(job);
  request.method = SynthMethod::ngram;  // the n-gram curves: no dominance blend's keys
  return synth_keys(info, job, recommended(info, request)).keys.key_set;
}

SynthResult run_synth(const SynthJob& job) {
  SynthResult out;
  out.summary = visit_model_file(job.model_bytes, job.model_path, [&]<class M>(const M& m) {
    require_phone_set(m.info.phones, PhoneSet::arpabet(), "ARPAbet", Location{job.model_path});
    const SynthRequest request = synth_request(job);
    const SynthSettings rec = recommended(m.info, request);
    const ModelInfo::Blend* dom = rec.dominance;
    if (job.method == "dominance" && !dom)
      throw OptionError(job.model_path +
                        ": --method dominance, but the model has no learned "
                        "dominance blend (coart learn --preset best makes one)");
    SynthKeys sk = synth_keys(m.info, job, rec);
    KeySetFile& keys = sk.keys;
    const double art = sk.articulation;
    const Eigen::VectorXd& g = sk.gain;
    const std::string& shapes = sk.shapes;
    const ShapeBoundsReport& bounded = sk.bounded;
    // the model's context-dependent keys, with its own key shapes
    const bool context = rec.context_keys;
    if (context)
      keys.overrides = context_overrides(keys.key_set, m.info.key_shapes->context, job.phones, g);
    SynthOptions o;
    o.fps = job.fps;
    o.max_frames = job.max_frames;
    o.lag = job.lag_from_model ? m.info.lag : job.lag;
    if (job.paper) o.plan = PlanOptions::paper();
    if (dom) o.dominance = dom->dominance;
    out.animation = synthesize(m, job.phones, keys.key_set, o, keys.overrides);
    out.phones = m.info.phones;
    out.timed_phones = job.phones;
    nlohmann::json summary{{"frames", out.animation.times.size()},
                           {"fps", o.fps},
                           {"lag", o.lag},
                           {"samples", out.animation.samples},
                           {"channels", out.animation.channels.size()},
                           {"model", job.model_path},
                           {"keys", keys.key_set.source},
                           {"method", dom ? "dominance" : "ngram"},
                           {"context_keys", context},
                           {"articulation", art},
                           {"jaw", job.jaw},
                           {"lips", job.lips},
                           {"shapes", shapes},
                           {"shape_keys_bounded", bounded.keys_moved},
                           {"rest", keys.key_set.phone_keys.row(0).isZero() ? "zero" : "capture"},
                           {"unresolved_phones", keys.unresolved}};
    if (!dom)  // how the planned n-gram segments were found; the dominance blend plans none
      summary["coverage"] = {{"exact", out.animation.coverage[0]},
                             {"class", out.animation.coverage[1]},
                             {"pooled", out.animation.coverage[2]},
                             {"linear", out.animation.coverage[3]}};
    return summary;
  });
  return out;
}

}  // namespace coart::tool
