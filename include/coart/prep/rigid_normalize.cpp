// The bodies of coart/prep/rigid_normalize.hpp (core/precompiled.hpp).
#include <coart/prep/rigid_normalize.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace coart {

namespace detail {
inline Eigen::Index marker_column(const MotionTrack& t, const std::string& name) {
  const Eigen::Index c = t.channel_index(name + ".x");
  if (c < 0 || t.channel_index(name + ".y") != c + 1 || t.channel_index(name + ".z") != c + 2)
    throw OptionError("rigid normalization: no marker '" + name + "' (channels " + name +
                      ".x/.y/.z) in " + t.source);
  return c;
}

/// Move every frame of `t` with all `rigid` columns finite onto frame `reference` by the
/// least-squares rigid motion (Kabsch: Eigen::umeyama without scaling) of those points, applied
/// to the points at `moved` (D columns each); frames missing a rigid point are left for gap
/// filling. Returns the largest RMS residual of the fitted rigid points over frames.
template <int D>
double fit_rigid_motion(MotionTrack& t, const std::vector<std::array<Eigen::Index, 3>>& rigid,
                        const std::vector<std::array<Eigen::Index, 3>>& moved,
                        Eigen::Index reference) {
  using Points = Eigen::Matrix<double, D, Eigen::Dynamic>;
  using Point = Eigen::Matrix<double, D, 1>;
  const auto k = static_cast<Eigen::Index>(rigid.size());
  auto point = [&](Eigen::Index f, const std::array<Eigen::Index, 3>& c) {
    Point p;
    for (int d = 0; d < D; ++d) p[d] = t.values(f, c[static_cast<std::size_t>(d)]);
    return p;
  };
  auto points = [&](Eigen::Index f) {
    Points p(D, k);
    for (Eigen::Index j = 0; j < k; ++j) p.col(j) = point(f, rigid[static_cast<std::size_t>(j)]);
    return p;
  };
  const Points ref = points(reference);
  double max_residual = 0;
  for (Eigen::Index f = 0; f < t.frames(); ++f) {
    const Points cur = points(f);
    if (!cur.allFinite()) continue;
    const Eigen::Matrix<double, D + 1, D + 1> tr = Eigen::umeyama(cur, ref, false);
    const Eigen::Matrix<double, D, D> r = tr.template topLeftCorner<D, D>();
    const Point s = tr.template topRightCorner<D, 1>();
    for (const auto& m : moved) {
      const Point p = r * point(f, m) + s;
      for (int d = 0; d < D; ++d) t.values(f, m[static_cast<std::size_t>(d)]) = p[d];
    }
    double res = 0;
    for (Eigen::Index j = 0; j < k; ++j) res += (r * cur.col(j) + s - ref.col(j)).squaredNorm();
    max_residual = std::max(max_residual, std::sqrt(res / static_cast<double>(k)));
  }
  return max_residual;
}
}  // namespace detail

COART_FUNCTION_BODY
RigidResult rigid_normalize(const MotionTrack& in, const RigidOptions& o) {
  if (in.channel_count() % 3 != 0)
    throw DimensionError("rigid normalization: the channels are not x/y/z triples");
  if (o.rigid.size() < 3) throw OptionError("rigid normalization needs at least 3 rigid markers");
  const Eigen::Index nose = detail::marker_column(in, o.nose);
  std::vector<Eigen::Index> rigid;
  for (const auto& r : o.rigid) rigid.push_back(detail::marker_column(in, r));
  const Eigen::Index n = in.frames(), m = in.channel_count() / 3;
  if (n == 0) return {in, 0, 0};

  RigidResult out{in, o.reference, 0};
  MotionTrack& t = out.track;
  // translate: nose to the origin
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d origin = in.values.row(i).segment<3>(nose).transpose();
    for (Eigen::Index k = 0; k < m; ++k) t.values.row(i).segment<3>(3 * k) -= origin.transpose();
  }
  if (out.reference < 0) {
    out.reference = 0;
    if (!o.upper_lip.empty() && !o.lower_lip.empty()) {
      const Eigen::Index ul = detail::marker_column(in, o.upper_lip),
                         ll = detail::marker_column(in, o.lower_lip);
      Eigen::VectorXd opening(n);
      for (Eigen::Index i = 0; i < n; ++i)
        opening[i] = (t.values.row(i).segment<3>(ul) - t.values.row(i).segment<3>(ll)).norm();
      std::vector<double> sorted(opening.data(), opening.data() + n);
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 10),
                       sorted.end());
      const double closed = sorted[static_cast<std::size_t>(n / 10)];
      const Eigen::RowVectorXd mean = t.values.colwise().mean();
      double best = INFINITY;
      for (Eigen::Index i = 0; i < n; ++i)
        if (opening[i] <= closed) {
          const double dist = (t.values.row(i) - mean).squaredNorm();
          if (dist < best) best = dist, out.reference = i;
        }
    }
  }
  if (out.reference >= n)
    throw OptionError("rigid normalization: reference frame " + std::to_string(out.reference) +
                      " of " + std::to_string(n));
  std::vector<std::array<Eigen::Index, 3>> rigid_points, all_points;
  for (Eigen::Index c : rigid) rigid_points.push_back({c, c + 1, c + 2});
  for (Eigen::Index k = 0; k < m; ++k) all_points.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  out.max_residual = detail::fit_rigid_motion<3>(t, rigid_points, all_points, out.reference);
  return out;
}

namespace detail {
template <int D>
RigidResult remove_rigid_motion(const MotionTrack& in, const std::vector<std::string>& rigid) {
  std::vector<std::array<Eigen::Index, 3>> moved;  // every marker of D axes
  for (const auto& m : marker_names(in, D == 3)) moved.push_back(marker_columns(in, m));
  std::vector<std::array<Eigen::Index, 3>> cols;
  for (const auto& r : rigid) cols.push_back(marker_columns(in, r));
  RigidResult out{in, -1, 0};
  for (Eigen::Index f = 0; f < in.frames() && out.reference < 0; ++f) {
    bool present = true;
    for (const auto& c : cols)
      for (int d = 0; d < D; ++d)
        present = present && std::isfinite(in.values(f, c[static_cast<std::size_t>(d)]));
    if (present) out.reference = f;
  }
  if (out.reference < 0) throw InputError(Location{in.source}, "no frame has every rigid marker");
  out.max_residual = fit_rigid_motion<D>(out.track, cols, moved, out.reference);
  return out;
}
}  // namespace detail

COART_FUNCTION_BODY
HeadMotionResult remove_head_motion(const MotionTrack& t, const HeadMotionOptions& o) {
  HeadMotionResult out{t, {}, -1, 0};
  if (o.mode == HeadMotionOptions::Mode::keep) return out;
  out.markers = o.mode == HeadMotionOptions::Mode::automatic ? reference_markers(t) : o.markers;
  if (out.markers.empty()) return out;
  const std::string where = t.source.empty() ? "the motion" : t.source;
  int dims = 0;
  for (const auto& m : out.markers) {
    const auto cols = detail::marker_columns(t, m);
    if (cols[0] < 0 || cols[1] < 0)
      throw OptionError("rigid markers: no marker '" + m + "' (channels " + m + ".x, " + m +
                        ".y) in " + where);
    const int d = cols[2] >= 0 ? 3 : 2;
    if (dims != 0 && d != dims)
      throw OptionError("rigid markers: '" + m + "' in " + where +
                        " does not have the axes of the first marker");
    dims = d;
  }
  if (out.markers.size() < static_cast<std::size_t>(dims))
    throw OptionError("rigid markers: " + std::to_string(dims) + "-D markers need at least " +
                      std::to_string(dims) + " rigid ones, " + std::to_string(out.markers.size()) +
                      " named for " + where);
  if (t.frames() == 0) return out;
  RigidResult r = dims == 3 ? detail::remove_rigid_motion<3>(t, out.markers)
                            : detail::remove_rigid_motion<2>(t, out.markers);
  out.track = std::move(r.track);
  out.reference = r.reference;
  out.max_residual = r.max_residual;
  return out;
}
}  // namespace coart
