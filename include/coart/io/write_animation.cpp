// The bodies of coart/io/write_animation.hpp (core/precompiled.hpp).
#include <coart/io/write_animation.hpp>

#include <coart/io/live_link_csv.hpp>
#include <coart/synth/visemes.hpp>

namespace coart {

namespace detail {
/// `t` with the values below animation_json_zero in magnitude set to 0.
inline MotionTrack without_dust(MotionTrack t) {
  t.values =
      t.values.unaryExpr([](double v) { return std::abs(v) < animation_json_zero ? 0.0 : v; });
  return t;
}
}  // namespace detail

namespace detail {

inline nlohmann::json rig_summary(const AnimatedRig& rig, const std::string& path) {
  return {{"path", path},
          {"meshes", rig.plan.meshes.size()},
          {"targets", rig.plan.target_count()},
          {"animated", rig.plan.matched()},
          {"unused_channels", rig.plan.unused_curves()}};
}
}  // namespace detail

COART_FUNCTION_BODY
nlohmann::json animation_json(const Animation& a, std::span<const std::string> key_shapes) {
  nlohmann::json j = motion_to_json(detail::without_dust(a.track()));
  nlohmann::json weights = nlohmann::json::array();
  for (std::size_t f = 0; f + 1 < a.weight_begin.size(); ++f) {
    nlohmann::json row = nlohmann::json::array();
    for (auto k = a.weight_begin[f]; k < a.weight_begin[f + 1]; ++k)
      row.push_back({a.weights[k].phone, std::abs(a.weights[k].weight) < animation_json_zero
                                             ? 0.0f
                                             : a.weights[k].weight});
    weights.push_back(std::move(row));
  }
  j["key_shapes"] = std::vector<std::string>(key_shapes.begin(), key_shapes.end());
  j["weights"] = std::move(weights);
  return j;
}
namespace detail {

/// The rig `o.rig` animated by `values` over `channels`; with the viseme weights beside them
/// when `!visemes_only` and the source's key shapes are ARPAbet phones.
COART_FUNCTION
AnimatedRig animation_rig(const AnimationSource& s, const std::vector<std::string>& channels,
                          const Eigen::MatrixXd& values, bool visemes_only,
                          const AnimationWriteOptions& o) {
  if (o.rig.empty()) throw OptionError("a .glb animation needs a rig .glb to animate");
  const Animation& r = s.animation;
  WeightAnimation a;
  a.name = "coart";
  a.names = channels;
  a.weights = values.cast<float>();
  if (!visemes_only && !s.key_shapes.empty()) try {  // beside the channels, for a viseme rig
      const VisemeWeights v = blend_visemes(r, s.key_shapes);
      a.secondary_from = a.names.size();
      a.names.insert(a.names.end(), v.names.begin(), v.names.end());
      Eigen::MatrixXf w(a.weights.rows(), a.weights.cols() + v.weights.cols());
      w << a.weights, v.weights.cast<float>();
      a.weights = std::move(w);
    } catch (const OptionError&) {  // key shapes of other phones: no visemes
    }
  for (double t : r.times) a.times.push_back(static_cast<float>(t));
  if (s.phones)
    for (const auto& p : s.phones->phones) a.phones.push_back({p.start, p.end, p.label});
  std::optional<TargetMap> map;
  if (!o.target_map.empty()) map = read_target_map(o.target_map);
  return animate_rig(read_file(o.rig), o.rig, a, map ? &*map : nullptr);
}
}  // namespace detail

COART_FUNCTION_BODY
AnimatedRig animation_rig(const AnimationSource& s, const AnimationWriteOptions& o) {
  return detail::animation_rig(s, s.animation.channels, s.animation.values, false, o);
}

COART_FUNCTION_BODY
AnimationWritten write_animation(OutputSet& out, const std::string& path, const AnimationSource& s,
                                 const AnimationWriteOptions& o) {
  AnimationWritten w;
  w.format = animation_format(path, o);
  if (o.head_motion && w.format != AnimationFormat::live_link_csv)
    throw OptionError(path + ": head motion goes into Live Link Face CSV only");
  const Animation& a = s.animation;
  std::optional<VisemeWeights> fit;
  if (o.oculus_visemes) {
    if (s.key_shapes.empty())
      throw OptionError(path + ": Oculus viseme weights need the phones of the blend weights");
    try {
      fit = blend_visemes(a, s.key_shapes);
    } catch (const Error& e) {
      throw OptionError(path + ": " + std::string(e.what()).substr(7));
    }
    w.summary["visemes"] = {
        {"set", "oculus"}, {"from", "blend weights"}, {"count", fit->names.size()}};
  }
  // the curves written: the channels, or the viseme weights of the blend
  const auto& channels = fit ? fit->names : a.channels;
  const Eigen::MatrixXd& values = fit ? fit->weights : a.values;
  auto track = [&] {  // as a MotionTrack (a copy), for the writers that take one
    MotionTrack t = a.track();
    t.channels = channels;
    t.values = values;
    return t;
  };
  switch (w.format) {
    case AnimationFormat::glb: {
      const AnimatedRig rig = detail::animation_rig(s, channels, values, fit.has_value(), o);
      w.rig_report = rig.plan.report();
      w.summary["rig"] = detail::rig_summary(rig, o.rig);
      out.add(path, rig.glb);
      break;
    }
    case AnimationFormat::curves_json:
      if (fit) {
        nlohmann::json j = motion_to_json(detail::without_dust(track()));
        j["visemes"] = w.summary["visemes"];
        out.add(path, dump_json(j) + "\n");
      } else {
        out.add(path, dump_json(animation_json(a, s.key_shapes)) + "\n");
      }
      break;
    case AnimationFormat::curves_csv:
      out.add_written(path,
                      [&](std::FILE* f) { return write_motion_csv(f, channels, a.times, values); });
      break;
    case AnimationFormat::live_link_csv: {
      std::vector<std::string> filled;
      out.add(path,
              live_link_face_csv(track(), {.head = o.head_motion}, &w.dropped_channels, &filled));
      if (o.head_motion)
        w.summary["head_motion"] = {{"source", o.head_motion->source}, {"columns", filled}};
      break;
    }
    case AnimationFormat::rhubarb_tsv:
    case AnimationFormat::rhubarb_json:
    case AnimationFormat::rhubarb_xml:
    case AnimationFormat::rhubarb_dat: {
      const auto cues = animation_mouth_cues(
          a, s.key_shapes, a.times.empty() ? 0.0 : a.times.back(), o.rhubarb_shapes);
      out.add(path,
              w.format == AnimationFormat::rhubarb_tsv    ? mouth_cues_tsv(cues, o.rhubarb_shapes)
              : w.format == AnimationFormat::rhubarb_json ? mouth_cues_json(cues, o.sound_file)
              : w.format == AnimationFormat::rhubarb_xml
                  ? mouth_cues_xml(cues, o.sound_file)
                  : mouth_cues_dat(cues, o.rhubarb_shapes, o.rhubarb_dat));
      w.summary["mouth_cues"] = cues.size();
      break;
    }
  }
  return w;
}
}  // namespace coart
