// A user's program with key shapes of its own types, from a learned model to frames through
// coart's documented API only: an ARKit mouth struct adapted with Boost.Hana (members take the
// model's channels by name) and a mesh type that is not Eigen (through a blendshape rig).
// Checks: the struct's members equal the channel animation's columns frame by frame, offline
// and streaming, under n-gram and dominance blending; the mesh frames equal an Eigen mesh's and
// the rig applied to the channel frames.
#include <coart/io/label_file.hpp>
#include <coart/synth.hpp>

#include <boost/hana/define_struct.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

// [struct]
struct ArkitMouth {
  BOOST_HANA_DEFINE_STRUCT(ArkitMouth, (float, jawOpen), (float, mouthClose), (float, mouthFunnel),
                           (float, mouthPucker), (float, mouthSmileLeft), (float, mouthSmileRight),
                           (float, mouthLowerDownLeft), (float, mouthUpperUpLeft));
};
// [struct]

struct WithTongue {  // the model has no tongueOut channel
  BOOST_HANA_DEFINE_STRUCT(WithTongue, (float, jawOpen), (float, tongueOut));
};

// [mesh]
struct Mesh {
  std::vector<std::array<float, 3>> v;  // vertex positions
};

template <>
struct coart::KeyShapeTraits<Mesh> {
  using Scalar = float;
  static_assert(sizeof(std::array<float, 3>) == 3 * sizeof(float));
  static Eigen::Map<Eigen::VectorXf> coeffs(Mesh& m) {
    return {reinterpret_cast<float*>(m.v.data()), 3 * static_cast<Eigen::Index>(m.v.size())};
  }
  static Eigen::Map<const Eigen::VectorXf> coeffs(const Mesh& m) {
    return {reinterpret_cast<const float*>(m.v.data()), 3 * static_cast<Eigen::Index>(m.v.size())};
  }
  static Mesh zero_like(const Mesh& m) { return {std::vector<std::array<float, 3>>(m.v.size())}; }
};
static_assert(coart::KeyShape<Mesh>);
// [mesh]

namespace {
int failures = 0;
void expect(bool ok, const char* what) {
  if (!ok) std::printf("FAILED: %s\n", what), ++failures;
}
}  // namespace

int main() {
  using Model = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
  // [synthesize]
  const auto model = coart::load_model<Model>(COART_MODEL);
  const coart::PhoneSequence phones = coart::read_label_file(COART_PHONES);
  const coart::KeySet keys = coart::KeySet::from_model(model.info);  // channel space
  const coart::KeySetOf<ArkitMouth> mouth = coart::key_set_of<ArkitMouth>(keys);
  const coart::SynthOptions options{.fps = 60};
  const coart::AnimationOf<ArkitMouth> a = coart::synthesize(model, phones, mouth, options);
  // a.frames[f].jawOpen, a.times[f]
  // [synthesize]

  // the channel animation's columns, frame by frame
  auto column = [&](const std::string& name) {
    return static_cast<Eigen::Index>(std::find(keys.channels.begin(), keys.channels.end(), name) -
                                     keys.channels.begin());
  };
  auto same_as_channels = [&](const coart::AnimationOf<ArkitMouth>& s, const coart::Animation& c) {
    if (s.frames.size() != c.times.size() || s.times != c.times) return false;
    double worst = 0;
    for (std::size_t f = 0; f < s.frames.size(); ++f) {
      const auto row = static_cast<Eigen::Index>(f);
      worst = std::max({worst, std::abs(s.frames[f].jawOpen - c.values(row, column("jawOpen"))),
                        std::abs(s.frames[f].mouthClose - c.values(row, column("mouthClose"))),
                        std::abs(s.frames[f].mouthPucker - c.values(row, column("mouthPucker")))});
    }
    return worst < 1e-5;
  };
  const coart::Animation channels = coart::synthesize(model, phones, keys, options);
  expect(same_as_channels(a, channels), "struct frames = channel columns (n-gram curves)");
  float lo = 1, hi = 0;
  for (const auto& f : a.frames) lo = std::min(lo, f.jawOpen), hi = std::max(hi, f.jawOpen);
  expect(hi - lo > 0.05f, "the jaw moves");

  // dominance blending, with the key shapes solved for it
  coart::SynthOptions dom = options;
  dom.dominance = model.info.blend(coart::BlendMethod::dominance)->dominance;
  const coart::KeySet dkeys =
      coart::KeySet::from_model(model.info, coart::KeySet::Kind::solved, "dominance");
  const auto dmouth = coart::key_set_of<ArkitMouth>(dkeys);
  expect(same_as_channels(coart::synthesize(model, phones, dmouth, dom),
                          coart::synthesize(model, phones, dkeys, dom)),
         "struct frames = channel columns (dominance)");

  // streaming gives the offline frames
  // [stream]
  coart::StreamOf<ArkitMouth, Model> stream(model, mouth, options);
  std::vector<ArkitMouth> streamed;
  auto sink = [&](double /*t*/, const ArkitMouth& frame) { streamed.push_back(frame); };
  for (const auto& p : phones.phones) stream.push(p, sink);
  stream.finish(sink);
  // [stream]
  bool same = streamed.size() == a.frames.size();
  for (std::size_t f = 0; same && f < streamed.size(); ++f)
    same = streamed[f].jawOpen == a.frames[f].jawOpen;
  expect(same, "streamed frames = offline frames");

  // a member without a channel is refused by name
  try {
    (void)coart::key_set_of<WithTongue>(keys);
    expect(false, "a missing member throws");
  } catch (const coart::OptionError& e) {
    expect(std::string(e.what()).find("'tongueOut'") != std::string::npos,
           "the error names the missing member");
  }

  // meshes through a rig: a random one, a shape for every channel
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0, 1);
  const int vertices = 40;
  Mesh neutral{std::vector<std::array<float, 3>>(vertices)};
  for (auto& p : neutral.v) p = {g(rng), g(rng), g(rng)};
  std::vector<Mesh> shapes;
  for (std::size_t c = 0; c < keys.channels.size(); ++c) {
    Mesh s = neutral;
    for (auto& p : s.v)
      for (auto& x : p) x += 0.1f * g(rng);
    shapes.push_back(std::move(s));
  }
  using EigenMesh = Eigen::Matrix<float, Eigen::Dynamic, 3>;
  auto to_eigen = [](const Mesh& m) {
    EigenMesh e(static_cast<Eigen::Index>(m.v.size()), 3);
    for (std::size_t i = 0; i < m.v.size(); ++i)
      for (int k = 0; k < 3; ++k) e(static_cast<Eigen::Index>(i), k) = m.v[i][k];
    return e;
  };
  std::vector<EigenMesh> eigen_shapes;
  for (const auto& s : shapes) eigen_shapes.push_back(to_eigen(s));
  // [rig]
  const coart::KeySetOf<Mesh> meshes = coart::mesh_key_set(keys, neutral, keys.channels, shapes);
  const coart::AnimationOf<Mesh> m = coart::synthesize(model, phones, meshes, options);
  // [rig]
  const auto e = coart::synthesize(
      model, phones, coart::mesh_key_set(keys, to_eigen(neutral), keys.channels, eigen_shapes),
      options);
  double worst = m.frames.size() == e.frames.size() ? 0 : 1;
  for (std::size_t f = 0; worst == 0 && f < m.frames.size(); ++f)
    worst = (to_eigen(m.frames[f]) - e.frames[f]).cwiseAbs().maxCoeff();
  expect(worst < 1e-6, "own mesh frames = Eigen mesh frames");
  // and the rig applied to the channel frames (of the key set without its range and its weight
  // rules: meshes are not clamped)
  coart::KeySet unclamped = keys;
  unclamped.lo.resize(0), unclamped.hi.resize(0);
  unclamped.weights = false;
  const coart::Animation u = coart::synthesize(model, phones, unclamped, options);
  const EigenMesh n = to_eigen(neutral);
  worst = 0;
  for (std::size_t f = 0; f < m.frames.size(); ++f) {
    EigenMesh rig = n;
    for (std::size_t c = 0; c < shapes.size(); ++c)
      rig +=
          static_cast<float>(u.values(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(c)) -
                             keys.origin[static_cast<Eigen::Index>(c)]) *
          (eigen_shapes[c] - n);
    worst =
        std::max(worst, static_cast<double>((to_eigen(m.frames[f]) - rig).cwiseAbs().maxCoeff()));
  }
  expect(worst < 1e-4, "mesh frames = the rig applied to the channel frames");

  std::printf("coart %s %s (%zu frames)\n", coart::version_string, failures ? "WRONG" : "ok",
              a.frames.size());
  return failures ? 1 : 0;
}
