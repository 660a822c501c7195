#pragma once
/// \file model.hpp
/// Model<Options...>: a learned co-articulation model. It holds, for each order n = 2..N, a table
/// from phone n-gram to n curves with error and count, the same tables over viseme classes (for
/// back-off), the pooled curve of each order, and the phone set (CurveInfo). It does not depend on
/// how a face is represented: that is the point of the paper. What travels with it (ModelBundle):
/// optionally data-driven key shapes (phone means in the training channel space, with channel
/// names and the PCA basis), the baselines' parameters and the fitted blends (BlendMethod).
///
/// Compile-time options, named tags in any order (defaults: Degree<3>, MaxOrder<3>):
///
///     using TriphoneModel = coart::Model<coart::Degree<3>, coart::MaxOrder<3>>;
///     coart::Model<coart::MaxOrder<4>, coart::Degree<5>> m;   // order does not matter
///     m.table<3>().find({aa, k, t});                           // a triphone entry or nullptr
///
/// Model is an alias: every spelling of one configuration (the options in any order, a default
/// given or left out) is the same type, BasicModel<degree, max order>, so that a function of the
/// model is compiled once for it (and, with coart::precompiled, comes from the library).
///
/// The tables are a Boost.Hana tuple of NgramTable<n, D>, n = 2..N, built from
/// hana::range_c<int, 2, N + 1>; nothing Hana appears in the public signatures.

#include <coart/core/recording_frame.hpp>
#include <coart/model/context_keys.hpp>
#include <coart/model/dominance.hpp>
#include <coart/model/ngram_table.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <Eigen/Core>
#include <boost/hana/at.hpp>
#include <boost/hana/for_each.hpp>
#include <boost/hana/range.hpp>
#include <boost/hana/transform.hpp>
#include <boost/hana/tuple.hpp>
#include <boost/hana/type.hpp>
#include <boost/hana/unpack.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace coart {

/// Polynomial degree of the curves (the paper: 3). 1 <= D <= 8.
template <int D>
struct Degree {
  static constexpr int value = D;
  static_assert(D >= 1 && D <= 8, "coart: DEGREE_MUST_BE_BETWEEN_1_AND_8");
};
/// Highest n-gram order (2 diphone, 3 triphone, 4 ...). 2 <= N <= 6.
template <int N>
struct MaxOrder {
  static constexpr int value = N;
  static_assert(N >= 2 && N <= 6, "coart: MAX_ORDER_MUST_BE_BETWEEN_2_AND_6");
};

namespace detail {
template <class T>
struct is_degree : std::false_type {};
template <int D>
struct is_degree<Degree<D>> : std::true_type {};
template <class T>
struct is_max_order : std::false_type {};
template <int N>
struct is_max_order<MaxOrder<N>> : std::true_type {};

/// The value of the first option that Is accepts, else Default (a second one is refused by a
/// static_assert in Model, not by a value that breaks the types after it).
template <template <class> class Is, int Default, class... Opts>
constexpr int option_value() {
  int v = Default;
  bool found = false;
  ((Is<Opts>::value && !found ? (v = Opts::value, found = true) : false), ...);
  return v;
}
template <template <class> class Is, class... Opts>
constexpr int option_count() {
  return (0 + ... + (Is<Opts>::value ? 1 : 0));
}
}  // namespace detail

/// A compile-time option of Model: Degree<D> or MaxOrder<N>.
template <class T>
concept ModelOption = detail::is_degree<T>::value || detail::is_max_order<T>::value;

/// The blending methods a model file can carry beside the curves (ModelBundle::blends), each
/// fitted on the model's training data: linear interpolation between samples, Cohen-Massaro with
/// one shared dominance and per viseme class (the baselines at full strength), and coart's
/// learned dominance blend, the one synthesis uses by default. The model file stores a method by
/// its name (blend_method_name).
enum class BlendMethod : std::uint8_t { linear, cohen_massaro_shared, cohen_massaro, dominance };

/// "linear", "cohen_massaro_shared", "cohen_massaro" or "dominance": the name in the model file,
/// its JSON export and evaluation.
inline std::string_view blend_method_name(BlendMethod m) {
  switch (m) {
    case BlendMethod::linear: return "linear";
    case BlendMethod::cohen_massaro_shared: return "cohen_massaro_shared";
    case BlendMethod::cohen_massaro: return "cohen_massaro";
    case BlendMethod::dominance: return "dominance";
  }
  return "?";
}

/// The method called `name` (blend_method_name), or nothing.
inline std::optional<BlendMethod> parse_blend_method(std::string_view name) {
  for (BlendMethod m : {BlendMethod::linear, BlendMethod::cohen_massaro_shared,
                        BlendMethod::cohen_massaro, BlendMethod::dominance})
    if (name == blend_method_name(m)) return m;
  return std::nullopt;
}

/// The paper's model beside its curves: the phone set and viseme classes the n-gram tables are
/// keyed by, and how the curves were learned (shrinkage, lag, the PCA space, the amounts of
/// training data). Enough to plan and render with keys from elsewhere.
struct CurveInfo {
  std::vector<std::string> phones;     ///< the phone set, silence first
  std::vector<std::string> classes;    ///< viseme class names
  std::vector<std::uint8_t> class_of;  ///< phone -> class
  double shrink = 0;                   ///< lambda of the shrinkage (0 = the paper)
  double lag = 0;                      ///< audio-to-motion lag used in training (s)
  int pca_dims = 0;                    ///< K of the training PCA space
  double pca_covered = 0;              ///< variance fraction K covered
  std::uint32_t training_frames = 0;
  std::uint32_t training_phones = 0;

  VisemeId class_of_phone(PhoneId p) const { return class_of.at(p); }
};

/// Data-driven key shapes: phone means in the training channel space (ModelBundle::KeyShapes; at
/// namespace scope so that std::optional<ModelKeyShapes> sees it complete, on clang too).
struct ModelKeyShapes {
  std::vector<std::string> channels;  ///< #C channel names
  Eigen::MatrixXd means;              ///< #phones by #C; rows of unseen phones are NaN
  std::vector<std::uint32_t> counts;  ///< samples per phone
  Eigen::VectorXd pca_mean;           ///< #C
  Eigen::MatrixXd pca_basis;          ///< #C by K
  /// Key shapes solved by least squares for this model's own blending of the training frames
  /// (learn/solve_key_shapes.hpp): #phones by #C, or empty. Model file version 3.
  Eigen::MatrixXd solved;
  double solved_ridge = 0;  ///< the ridge toward the phone means they were solved with
  /// The range of each channel over the training frames (#C each, or empty): output that is
  /// articulated beyond the fit is clamped to it. Model file version 5.
  Eigen::VectorXd lo, hi;
  /// Where the training recordings were moved to (prep/normalize.hpp; empty: not normalized):
  /// held-out recordings are moved there too before they are scored. Model file version 6.
  RecordingFrame frame;
  /// Context-dependent offsets of the key shapes (model/context_keys.hpp; empty = none), in
  /// these channels. Model file version 7.
  ContextKeys context;
};

/// What travels with the curves, learned on the same training data: the key shapes (phone means,
/// solved keys, channel ranges, the recording frame, context offsets), the Cohen-Massaro
/// baseline's parameters, and the blending methods with their keys and calibration (gain,
/// articulation).
struct ModelBundle {
  double cm_theta = 20;  ///< the Cohen-Massaro baseline fitted on the same training data (1/s)
  double cm_c = 1;       ///< its exponent

  /// Data-driven key shapes (optional): phone means in the training channel space.
  using KeyShapes = ModelKeyShapes;
  std::optional<KeyShapes> key_shapes;

  /// A blending method fitted on the same training data (model file version 4): the baselines
  /// at full strength and coart's learned dominance blend, each with the key shapes solved for
  /// its own blending (in the key-shape channel space; empty = use the phone means).
  struct Blend {
    BlendMethod method = BlendMethod::linear;
    bool linear = false;   ///< linear interpolation between samples (else dominance blending)
    Dominance dominance;   ///< its parameters (unused when linear)
    Eigen::MatrixXd keys;  ///< #phones by #C, or empty
    /// Model file version 5, with `keys`: the per-channel output gain about the origin that
    /// cross-validation chose (already applied to `keys`; #C, or empty = none), and the
    /// articulation: the further gain that brings the cross-validated range ratio up to the
    /// target (applied at synthesis by default, not to `keys`; 1 = none).
    Eigen::VectorXd gain;
    double articulation = 1;

    /// The method's name (blend_method_name): "linear", "dominance", ...
    std::string name() const { return std::string(blend_method_name(method)); }
  };
  std::vector<Blend> blends;
  double blend_ridge = 0;  ///< the ridge the blends' key shapes were solved with

  /// The blend of `method`, or nullptr.
  const Blend* blend(BlendMethod method) const {
    for (const auto& b : blends)
      if (b.method == method) return &b;
    return nullptr;
  }
  /// The blend a name from a command line or a file gives (blend_method_name), or nullptr (an
  /// unknown name too).
  const Blend* find_blend(std::string_view name) const {
    const std::optional<BlendMethod> m = parse_blend_method(name);
    return m ? blend(*m) : nullptr;
  }
};

/// What a model knows besides its curves, as its file holds it: the paper's part (CurveInfo:
/// phones, classes, how the curves were learned) and what travels with it (ModelBundle: keys,
/// blends, calibration, ranges, the recording frame). A function that needs one part takes it
/// (recommended() takes the bundle); a ModelInfo is either.
///
///     model.info.phones;                                    // CurveInfo
///     model.info.blend(coart::BlendMethod::dominance);      // ModelBundle
///     const coart::CurveInfo& curves = model.info.curves();
struct ModelInfo : CurveInfo, ModelBundle {
  const CurveInfo& curves() const { return *this; }
  CurveInfo& curves() { return *this; }
  const ModelBundle& bundle() const { return *this; }
  ModelBundle& bundle() { return *this; }
};

/// The model of polynomial degree Deg and max order MaxN (Model<Degree<Deg>, MaxOrder<MaxN>>).
template <int Deg, int MaxN>
class BasicModel {
 public:
  static constexpr int degree = Degree<Deg>::value;  // the options check the ranges
  static constexpr int max_order = MaxOrder<MaxN>::value;

  template <int N>
  using Table = NgramTable<N, degree>;
  template <int N>
  using Entry = NgramEntry<N, degree>;

  /// The exact (phone) table of order N.
  template <int N>
  const Table<N>& table() const {
    return boost::hana::at_c<N - 2>(tables_);
  }
  template <int N>
  Table<N>& table() {
    return boost::hana::at_c<N - 2>(tables_);
  }
  /// The viseme-class table of order N (keys are class ids widened to PhoneId).
  template <int N>
  const Table<N>& class_table() const {
    return boost::hana::at_c<N - 2>(class_tables_);
  }
  template <int N>
  Table<N>& class_table() {
    return boost::hana::at_c<N - 2>(class_tables_);
  }
  /// The pooled curve of order N: fitted to every relation of that order.
  template <int N>
  const Entry<N>& pooled() const {
    return boost::hana::at_c<N - 2>(pooled_);
  }
  template <int N>
  Entry<N>& pooled() {
    return boost::hana::at_c<N - 2>(pooled_);
  }

  ModelInfo info;

  /// Calls f(std::integral_constant<int, n>) for n = 2..N.
  template <class F>
  static void for_each_order(F&& f) {
    boost::hana::for_each(boost::hana::range_c<int, 2, max_order + 1>,
                          [&](auto n) { f(std::integral_constant<int, decltype(n)::value>{}); });
  }

  /// The number of exact (phone) n-gram entries of each order, n = 2..N (element 0 is n = 2);
  /// the class tables are not counted (class_table<n>().size()).
  std::vector<std::size_t> counts() const {
    std::vector<std::size_t> c;
    for_each_order([&](auto n) { c.push_back(table<decltype(n)::value>().size()); });
    return c;
  }

 private:
  static constexpr auto orders_ = boost::hana::range_c<int, 2, max_order + 1>;
  template <class F>
  static constexpr auto tuple_of(F f) {
    return boost::hana::unpack(orders_,
                               [f](auto... n) { return boost::hana::make_tuple(f(n)...); });
  }
  using Tables =
      decltype(tuple_of([](auto n) { return NgramTable<decltype(n)::value, degree>{}; }));
  using Pooled =
      decltype(tuple_of([](auto n) { return NgramEntry<decltype(n)::value, degree>{}; }));
  Tables tables_{};
  Tables class_tables_{};
  Pooled pooled_{};
};

namespace detail {
template <ModelOption... Opts>
struct model_of {
  static_assert(option_count<is_degree, Opts...>() <= 1, "coart: MODEL_TAKES_ONE_DEGREE_OPTION");
  static_assert(option_count<is_max_order, Opts...>() <= 1,
                "coart: MODEL_TAKES_ONE_MAX_ORDER_OPTION");
  using type =
      BasicModel<option_value<is_degree, 3, Opts...>(), option_value<is_max_order, 3, Opts...>()>;
};
}  // namespace detail

/// The model of the options Opts (Degree<D>, MaxOrder<N>; in any order, each at most once).
template <ModelOption... Opts>
using Model = typename detail::model_of<Opts...>::type;

using DiphoneModel = Model<Degree<3>, MaxOrder<2>>;
using TriphoneModel = Model<Degree<3>, MaxOrder<3>>;

}  // namespace coart
