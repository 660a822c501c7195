// The bodies of coart/learn/blend_keys.hpp (core/precompiled.hpp).
#include <coart/learn/blend_keys.hpp>

#include <coart/model/midpoint_samples.hpp>

#define COART_DETAIL_INSIDE
#include <coart/detail/small_symmetric.hpp>
#undef COART_DETAIL_INSIDE

namespace coart {

COART_FUNCTION_BODY
void take_frames_between_samples(const std::vector<double>& times, const Eigen::MatrixXd& frames,
                                 BlendPiece& b) {
  std::vector<Eigen::Index> rows;
  b.times.clear();
  for (std::size_t f = 0; f < times.size(); ++f)
    if (times[f] >= b.sample_times.front() && times[f] <= b.sample_times.back()) {
      rows.push_back(static_cast<Eigen::Index>(f));
      b.times.push_back(times[f]);
    }
  b.frames = frames(rows, Eigen::all);
}

COART_FUNCTION_BODY
std::vector<BlendPiece> blend_pieces(const Dataset& ds, double lag) {
  std::vector<BlendPiece> out;
  for (const auto& piece : ds.pieces) {
    if (piece.times.empty()) continue;
    BlendPiece b;
    MidpointSamples s = midpoint_samples(piece.phones, lag, piece.times);
    b.sample_times = std::move(s.times);
    b.phones = std::move(s.phones);
    b.durations = std::move(s.durations);
    if (b.sample_times.size() < 2) continue;
    take_frames_between_samples(piece.times, piece.channels, b);
    out.push_back(std::move(b));
  }
  return out;
}

COART_FUNCTION_BODY
Eigen::MatrixXd solve_blend_keys(const std::vector<BlendPiece>& pieces,
                                 const std::vector<BlendMatrix>& blends,
                                 const Eigen::MatrixXd& prior, const Eigen::VectorXd& origin,
                                 double ridge) {
  if (!(ridge > 0)) throw OptionError("solving key shapes: the ridge must be > 0");
  if (pieces.size() != blends.size())
    throw DimensionError("solving key shapes: one blend per piece is needed");
  const Eigen::Index P = prior.rows(), C = prior.cols();
  if (origin.size() != C) throw DimensionError("solving key shapes: origin and prior differ");
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(P, P), rhs = Eigen::MatrixXd::Zero(P, C);
  std::vector<double> w(static_cast<std::size_t>(P), 0.0);
  std::vector<Eigen::Index> touched;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const auto& piece = pieces[k];
    const auto& b = blends[k];
    if (b.rows() != piece.times.size())
      throw DimensionError("solving key shapes: a blend's rows differ from its piece's frames");
    for (std::size_t f = 0; f < b.rows(); ++f) {
      touched.clear();
      for (std::size_t e = b.row_start[f]; e < b.row_start[f + 1]; ++e) {
        const auto p = static_cast<Eigen::Index>(piece.phones.at(b.sample[e]));
        if (w[static_cast<std::size_t>(p)] == 0.0) touched.push_back(p);
        w[static_cast<std::size_t>(p)] += b.weight[e];
      }
      const Eigen::RowVectorXd y =
          piece.frames.row(static_cast<Eigen::Index>(f)) - origin.transpose();
      for (auto p : touched) {
        const double wp = w[static_cast<std::size_t>(p)];
        for (auto q : touched) gram(p, q) += wp * w[static_cast<std::size_t>(q)];
        rhs.row(p) += wp * y;
      }
      for (auto p : touched) w[static_cast<std::size_t>(p)] = 0.0;
    }
  }
  gram.diagonal().array() += ridge;
  Eigen::MatrixXd keys = rhs + ridge * (prior.rowwise() - origin.transpose());
  if (!detail::spd_solve(gram, keys))
    throw NumericError("solving key shapes: the normal equations are not positive definite");
  return keys.rowwise() + origin.transpose();
}
}  // namespace coart
