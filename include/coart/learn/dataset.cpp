// The bodies of coart/learn/dataset.hpp (core/precompiled.hpp).
#include <coart/learn/dataset.hpp>

#include <coart/prep/fill_gaps.hpp>

namespace coart {

COART_FUNCTION_BODY
Dataset build_dataset(const std::vector<TakeInput>& takes, const DatasetOptions& o) {
  if (takes.empty()) throw OptionError("learn: no input takes");
  Dataset ds;
  std::vector<std::string> units;  // the first take's
  std::vector<MotionTrack> selected;
  std::vector<RecordingFrame> frames;
  for (const auto& take : takes) {
    selected.push_back(o.channels.empty() ? take.motion : select_channels(take.motion, o.channels));
    const MotionTrack& m = selected.back();
    if (ds.channels.empty()) {
      ds.channels = m.channels;
      units = m.units;
    } else if (m.channels != ds.channels) {
      throw DimensionError(take.motion.source +
                           ": its selected channels differ from the first take's");
    }
    frames.push_back(recording_frame(m, take.phones, o.normalize));
  }
  ds.frame = average_frame(frames);
  for (std::size_t k = 0; k < takes.size(); ++k) {
    const TakeInput& take = takes[k];
    const MotionTrack m = normalize(std::move(selected[k]), frames[k], ds.frame);
    const FilledTrack filled = fill_gaps(m, o.max_gap);
    for (auto [a, b] : filled.pieces) {
      DatasetPiece piece;
      std::vector<Eigen::Index> keep;
      for (Eigen::Index f = a; f < b; ++f) {
        const double t = filled.track.times[static_cast<std::size_t>(f)];
        // frames within the range, with a margin for the lag (the sampler uses what it needs)
        if (t >= take.range_start - 0.3 && t <= take.range_end + 0.3) keep.push_back(f);
      }
      if (keep.size() < 2) continue;
      piece.channels.resize(static_cast<Eigen::Index>(keep.size()), m.channel_count());
      for (std::size_t i = 0; i < keep.size(); ++i) {
        piece.channels.row(static_cast<Eigen::Index>(i)) = filled.track.values.row(keep[i]);
        piece.times.push_back(filled.track.times[static_cast<std::size_t>(keep[i])]);
      }
      piece.phones.source = take.phones.source;
      piece.phones.format = take.phones.format;
      for (const auto& ph : take.phones.phones)
        if (ph.start >= take.range_start - 1e-9 && ph.end <= take.range_end + 1e-9)
          piece.phones.phones.push_back(ph);
      ds.pieces.push_back(std::move(piece));
    }
  }
  if (ds.pieces.empty()) throw OptionError("learn: no complete motion inside the given ranges");
  Eigen::Index n = 0;
  for (const auto& p : ds.pieces) n += p.channels.rows();
  Eigen::MatrixXd all(n, static_cast<Eigen::Index>(ds.channels.size()));
  n = 0;
  for (const auto& p : ds.pieces) {
    all.middleRows(n, p.channels.rows()) = p.channels;
    n += p.channels.rows();
  }
  const Eigen::VectorXd w =
      o.balance_units ? channel_weights(all, units) : Eigen::VectorXd::Ones(all.cols());
  ds.pca = (w.array() == 1).all() ? em_pca(all, o.pca) : weighted_pca(all, w, o.pca);
  for (auto& p : ds.pieces) p.coeffs = ds.pca.project(p.channels);
  return ds;
}
}  // namespace coart
