// The library end to end: learn a model from motion + alignment, then synthesize new speech
// offline and streaming, with key shapes of your own type. Run from the build tree; it reads the
// bundled BEAT take (path given as the first argument).
#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learner.hpp>
#include <coart/synth/stream.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string take = argv[1];  // .../26_reamey_0_103_103_head
  // [learn]
  const auto motion = coart::read_beat_json(take + ".json");
  const auto phones = coart::read_textgrid(take + ".TextGrid");
  const auto ds = coart::build_dataset({{motion, phones, 0.0, 39.9}});  // ARKit mouth channels
  const double lag = 0.15;
  using Model = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
  Model model = coart::learn<Model>(ds.utterances(lag), {.shrink = 5});
  model.info.key_shapes = coart::phone_mean_key_shapes(ds, lag, model.info.phones.size());
  // [learn]

  // [synthesize]
  coart::PhoneSequence test = phones;
  std::erase_if(test.phones, [](const coart::TimedPhone& p) { return p.start < 39.9; });
  const auto keys = coart::KeySet::from_model(model.info, coart::KeySet::Kind::means);
  const coart::Animation anim = coart::synthesize(model, test, keys, {.fps = 60, .start = 39.9});
  std::printf("offline: %zu frames of %zu channels, %.0f%% exact n-gram segments\n",
              anim.times.size(), anim.channels.size(), 100 * anim.coverage[0]);
  // [synthesize]

  // [stream]
  coart::Stream<Model> stream(model, keys, {.fps = 60, .start = 39.9});
  std::size_t frames = 0;
  double worst = 0;
  auto sink = [&](double, const Eigen::RowVectorXd& frame) {
    worst = std::max(worst, (frame - anim.values.row(static_cast<Eigen::Index>(frames))).norm());
    ++frames;
  };
  for (const auto& p : test.phones) stream.push(p, sink);  // frames arrive as they are final
  stream.finish(sink);
  std::printf("streaming: %zu frames, largest difference to offline %g\n", frames, worst);
  // [stream]
  return frames == anim.times.size() && worst < 1e-12 ? 0 : 1;
}
