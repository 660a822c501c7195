// The bodies of coart/learn/learner.hpp (core/precompiled.hpp).
#include <coart/learn/learner.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>

namespace coart {

namespace detail {
/// Relation points in occurrence order: t and the N weights as separate arrays.
template <int N>
struct Bucket {
  std::vector<double> t;
  std::array<std::vector<double>, N> w;
  std::uint32_t count = 0;
  void add(const std::vector<Relation<N>>& rels) {
    ++count;
    for (const auto& r : rels) {
      t.push_back(r.t);
      for (int j = 0; j < N; ++j)
        w[static_cast<std::size_t>(j)].push_back(r.w[static_cast<std::size_t>(j)]);
    }
  }
};

/// The points of one n-gram, as views.
template <int N>
struct BucketView {
  std::span<const double> t;
  std::array<std::span<const double>, N> w;
  std::uint32_t count = 0;

  static BucketView of(const Bucket<N>& b) {
    BucketView v{b.t, {}, b.count};
    for (std::size_t j = 0; j < N; ++j) v.w[j] = b.w[j];
    return v;
  }
};

/// Occurrences grouped by n-gram, flat: a hash from key to bucket and one record per occurrence
/// (its bucket and its run of points in the pooled arrays); group() orders the buckets by key and
/// the occurrences by bucket (a counting sort, stable), and gather() copies one bucket's points
/// into a reused scratch bucket, in occurrence order. Linear in the points; only the distinct
/// keys are sorted; no allocation per bucket.
template <int N>
class Buckets {
 public:
  void add(const NgramKey<N>& key, std::size_t first_point, std::size_t points) {
    bool inserted = false;
    const std::uint32_t b =
        index_.find_or_insert(key, static_cast<std::uint32_t>(keys_.size()), inserted);
    if (inserted) {
      keys_.push_back(key);
      counts_.push_back(0);
    }
    ++counts_[b];
    occurrences_.push_back({b, first_point, points});
  }

  void group() {
    order_.resize(keys_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = static_cast<std::uint32_t>(k);
    std::sort(order_.begin(), order_.end(),
              [this](std::uint32_t a, std::uint32_t b) { return keys_[a] < keys_[b]; });
    starts_.assign(keys_.size() + 1, 0);
    std::vector<std::uint32_t> cursor(keys_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) {
      cursor[order_[k]] = starts_[k];
      starts_[k + 1] = starts_[k] + counts_[order_[k]];
    }
    sorted_.resize(occurrences_.size());
    for (std::size_t o = 0; o < occurrences_.size(); ++o)
      sorted_[cursor[occurrences_[o].bucket]++] = static_cast<std::uint32_t>(o);
  }

  std::size_t size() const { return keys_.size(); }
  /// The k-th bucket in key order (after group()).
  const NgramKey<N>& key(std::size_t k) const { return keys_[order_[k]]; }
  /// The k-th bucket's points, gathered from `all` into `out` (in occurrence order).
  void gather(std::size_t k, const Bucket<N>& all, Bucket<N>& out) const {
    out.t.clear();
    for (auto& w : out.w) w.clear();
    out.count = counts_[order_[k]];
    for (std::uint32_t i = starts_[k]; i < starts_[k + 1]; ++i) {
      const Occurrence& o = occurrences_[sorted_[i]];
      const auto b = all.t.begin() + static_cast<std::ptrdiff_t>(o.first);
      out.t.insert(out.t.end(), b, b + static_cast<std::ptrdiff_t>(o.points));
      for (std::size_t j = 0; j < N; ++j) {
        const auto bw = all.w[j].begin() + static_cast<std::ptrdiff_t>(o.first);
        out.w[j].insert(out.w[j].end(), bw, bw + static_cast<std::ptrdiff_t>(o.points));
      }
    }
  }

 private:
  struct Occurrence {
    std::uint32_t bucket;
    std::size_t first, points;
  };
  NgramIndex<N> index_;
  std::vector<NgramKey<N>> keys_;      ///< in first-seen order
  std::vector<std::uint32_t> counts_;  ///< occurrences per bucket
  std::vector<Occurrence> occurrences_;
  std::vector<std::uint32_t> order_;   ///< buckets in key order
  std::vector<std::uint32_t> starts_;  ///< k-th bucket's occurrences: sorted_[starts_[k] ..)
  std::vector<std::uint32_t> sorted_;  ///< occurrences by bucket
};

template <int N, int D>
NgramEntry<N, D> fit_bucket(const BucketView<N>& b, double shrink, const NgramEntry<N, D>* parent) {
  NgramEntry<N, D> e;
  e.count = b.count;
  e.points = static_cast<std::uint32_t>(b.t.size());
  for (int j = 0; j < N; ++j) {
    typename Polynomial<D>::FitOptions o;
    if (parent && shrink > 0 && b.count > 0) {
      o.prior = parent->curves[static_cast<std::size_t>(j)];
      o.ridge = shrink * static_cast<double>(b.t.size()) / static_cast<double>(b.count);
    }
    const auto fit = Polynomial<D>::fit(b.t, b.w[static_cast<std::size_t>(j)], o);
    e.curves[static_cast<std::size_t>(j)] = fit.curve;
    e.error += fit.mean_squared_error;
  }
  return e;
}
}  // namespace detail

template <class M>
M learn(const std::vector<Utterance>& utterances, const LearnOptions& options) {
  constexpr int D = M::degree;
  const PhoneSet& ps = options.phones ? *options.phones : PhoneSet::arpabet();
  const VisemeMap& vm = options.visemes ? *options.visemes : VisemeMap::oculus15();
  if (!(options.shrink >= 0)) throw OptionError("learn: the shrinkage lambda must be >= 0");
  M model;
  model.info.phones.assign(ps.names().begin(), ps.names().end());
  model.info.classes.assign(vm.class_names().begin(), vm.class_names().end());
  for (std::size_t p = 0; p < ps.size(); ++p)
    model.info.class_of.push_back(vm.of(static_cast<PhoneId>(p)));
  model.info.shrink = options.shrink;
  if (!utterances.empty()) model.info.pca_dims = static_cast<int>(utterances.front().coeffs.cols());

  std::vector<std::vector<PhoneSample>> samples;
  for (const auto& u : utterances) {
    samples.push_back(phone_samples(u.times, u.phones));
    model.info.training_frames += static_cast<std::uint32_t>(u.times.size());
    model.info.training_phones += static_cast<std::uint32_t>(samples.back().size());
  }

  M::for_each_order([&](auto order) {
    constexpr int N = decltype(order)::value;
    detail::Buckets<N> exact, classes;
    detail::Bucket<N> pooled;  // every point, in occurrence order
    std::vector<Relation<N>> scratch;
    for (std::size_t ui = 0; ui < utterances.size(); ++ui) {
      for_each_occurrence<N>(utterances[ui], samples[ui], scratch,
                             [&](const NgramKey<N>& key, std::size_t, const auto& rels) {
                               const std::size_t first = pooled.t.size();
                               pooled.add(rels);
                               exact.add(key, first, rels.size());
                               NgramKey<N> ck;
                               for (int j = 0; j < N; ++j)
                                 ck[static_cast<std::size_t>(j)] =
                                     vm.of(key[static_cast<std::size_t>(j)]);
                               classes.add(ck, first, rels.size());
                             });
      if (options.progress) options.progress(N, ui + 1, utterances.size());
    }
    exact.group();
    classes.group();
    auto& pooled_entry = model.template pooled<N>();
    pooled_entry = detail::fit_bucket<N, D>(detail::BucketView<N>::of(pooled), 0, nullptr);
    detail::Bucket<N> points;  // one bucket's points at a time
    auto& ct = model.template class_table<N>();
    ct.reserve(classes.size());
    for (std::size_t b = 0; b < classes.size(); ++b) {
      classes.gather(b, pooled, points);
      ct[classes.key(b)] = detail::fit_bucket<N, D>(detail::BucketView<N>::of(points),
                                                    options.shrink, &pooled_entry);
    }
    auto& et = model.template table<N>();
    et.reserve(exact.size());
    for (std::size_t b = 0; b < exact.size(); ++b) {
      const auto& k = exact.key(b);
      NgramKey<N> ck;
      for (int j = 0; j < N; ++j)
        ck[static_cast<std::size_t>(j)] = vm.of(k[static_cast<std::size_t>(j)]);
      const auto* parent = ct.find(ck);
      exact.gather(b, pooled, points);
      et[k] = detail::fit_bucket<N, D>(detail::BucketView<N>::of(points), options.shrink,
                                       parent ? parent : &pooled_entry);
    }
  });
  return model;
}

#ifdef COART_PRECOMPILED
#define COART_DETAIL_INSTANCES(D, N)                                           \
  template Model<Degree<D>, MaxOrder<N>> learn<Model<Degree<D>, MaxOrder<N>>>( \
      const std::vector<Utterance>&, const LearnOptions&);
COART_MODEL_GRID(COART_DETAIL_INSTANCES)
#undef COART_DETAIL_INSTANCES
#endif
}  // namespace coart
