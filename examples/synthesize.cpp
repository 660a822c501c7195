// The library end to end: learn a model from motion + alignment, then synthesize new speech
// offline and streaming, with key shapes of your own type (an ARKit mouth struct adapted with
// Boost.Hana). Run from the build tree; it reads the bundled BEAT take (path given as the first
// argument).
#include <coart/io/beat_json.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/learn/key_shapes.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/track_of.hpp>
#include <coart/synth/stream.hpp>

#include <boost/hana/define_struct.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

// [struct]
struct Mouth {  // members take the model's channels of the same name
  BOOST_HANA_DEFINE_STRUCT(Mouth, (float, jawOpen), (float, mouthClose), (float, mouthFunnel),
                           (float, mouthPucker), (float, mouthSmileLeft), (float, mouthSmileRight));
};
// [struct]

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

  // [own type]
  const coart::KeySetOf<Mouth> mouth = coart::key_set_of<Mouth>(keys);  // by channel name
  const coart::AnimationOf<Mouth> frames =
      coart::synthesize(model, test, mouth, {.fps = 60, .start = 39.9});
  // frames.frames[f].jawOpen is the channel animation's jawOpen at frames.times[f]
  // [own type]
  const auto jaw = static_cast<Eigen::Index>(
      std::find(keys.channels.begin(), keys.channels.end(), "jawOpen") - keys.channels.begin());
  double own = 0;
  for (std::size_t f = 0; f < frames.frames.size(); ++f)
    own = std::max(
        own, std::abs(frames.frames[f].jawOpen - anim.values(static_cast<Eigen::Index>(f), jaw)));
  std::printf("as Mouth structs: %zu frames, largest jawOpen difference to the channels %.1g\n",
              frames.frames.size(), own);

  // [stream]
  coart::StreamOf<Mouth, Model> stream(model, mouth, {.fps = 60, .start = 39.9});
  std::size_t n = 0;
  double worst = 0;
  auto sink = [&](double, const Mouth& frame) {  // each frame as soon as it is final
    if (n >= frames.frames.size()) return void(++n);
    const Mouth& offline = frames.frames[n++];
    worst = std::max({worst, static_cast<double>(std::abs(frame.jawOpen - offline.jawOpen)),
                      static_cast<double>(std::abs(frame.mouthPucker - offline.mouthPucker))});
  };
  for (const auto& p : test.phones) stream.push(p, sink);
  stream.finish(sink);
  std::printf("streaming: %zu frames, largest difference to offline %g\n", n, worst);
  // [stream]

  // [track of frames]
  const coart::MotionTrack track = coart::track_of(frames);  // one channel per member of Mouth
  // coart::TakeInput{track, test} learns from these frames as from a capture
  // [track of frames]
  const bool same_track = track.channels.size() == coart::channel_names<Mouth>().size() &&
                          track.times == frames.times &&
                          track.values(0, 0) == frames.frames[0].jawOpen;
  std::printf("as a track to learn from: %lld frames of %zu channels\n",
              static_cast<long long>(track.frames()), track.channels.size());
  const bool ok =
      n == anim.times.size() && frames.frames.size() == n && worst == 0 && own < 1e-5 && same_track;
  return ok ? 0 : 1;
}
