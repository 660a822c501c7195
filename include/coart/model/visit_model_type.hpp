#pragma once
/// \file visit_model_type.hpp
/// visit_model_type(degree, order, f): from a runtime polynomial degree and max n-gram order (a
/// command-line option, a model file's header) to the compiled type Model<Degree<D>,
/// MaxOrder<N>>, by calling `f.template operator()<M>()` for that type. Every supported pair is
/// one instantiation of `f`, so a program that calls it compiles all of them; ModelTypes<...>
/// visits a part of the grid, so that a program can split the instantiations over several
/// translation units (each part in its own, built in parallel) and pick the part at run time with
/// ModelTypes<...>::contains.
///
///     coart::visit_model_type(degree, order, [&]<class M>() {
///       M m = coart::learn<M>(utterances, options);
///       coart::save_model(path, m);
///     });
///     using Cubic = coart::ModelTypes<3, 3, 2, 4>;  // degree 3, orders 2..4
///     if (Cubic::contains(degree, order)) Cubic::visit(degree, order, f);
///
/// Every call of `f` must return the same type (the result of the visit). A degree or order
/// outside the part visited is refused with an OptionError that names the supported range:
/// "the degree must be 1..8, not 9". Model itself allows orders up to 6; the visitor stops at
/// model_order_max (4) because every order multiplies the instantiations by eight.

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/model.hpp>

#include <cstddef>
#include <string>
#include <tuple>
#include <utility>

namespace coart {

/// The degrees and orders that visit_model_type instantiates (and coart::precompiled compiles:
/// COART_MODEL_GRID in core/precompiled.hpp lists the same grid).
inline constexpr int model_degree_min = 1, model_degree_max = 8;
inline constexpr int model_order_min = 2, model_order_max = 4;

namespace detail {
// COART_MODEL_GRID (core/precompiled.hpp, what coart::precompiled compiles) must list exactly
// the types visit_model_type visits: each pair once, all of them.
#define COART_DETAIL_PAIR(D, N) {D, N},
inline constexpr int model_grid[][2] = {COART_MODEL_GRID(COART_DETAIL_PAIR)};
#undef COART_DETAIL_PAIR
consteval bool model_grid_is_the_visited_one() {
  constexpr int degrees = model_degree_max - model_degree_min + 1;
  constexpr int orders = model_order_max - model_order_min + 1;
  bool seen[degrees * orders] = {};
  for (const auto& [d, n] : model_grid) {
    if (d < model_degree_min || d > model_degree_max || n < model_order_min || n > model_order_max)
      return false;
    bool& s = seen[(n - model_order_min) * degrees + d - model_degree_min];
    if (s) return false;
    s = true;
  }
  for (bool s : seen)
    if (!s) return false;
  return true;
}
static_assert(model_grid_is_the_visited_one(),
              "COART_MODEL_GRID (core/precompiled.hpp) must list the grid visit_model_type visits");
}  // namespace detail

namespace detail {
template <int D, int N, int FirstDegree, int LastDegree, int LastOrder, class F>
decltype(auto) visit_model_type_from(int degree, int order, F& f) {
  if constexpr (D == LastDegree && N == LastOrder) {
    return f.template operator()<Model<Degree<D>, MaxOrder<N>>>();
  } else {
    if (degree == D && order == N) return f.template operator()<Model<Degree<D>, MaxOrder<N>>>();
    if constexpr (D < LastDegree)
      return visit_model_type_from<D + 1, N, FirstDegree, LastDegree, LastOrder>(degree, order, f);
    else
      return visit_model_type_from<FirstDegree, N + 1, FirstDegree, LastDegree, LastOrder>(
          degree, order, f);
  }
}
}  // namespace detail

/// The model types of degrees FirstDegree..LastDegree and orders FirstOrder..LastOrder (a part of
/// the supported grid).
template <int FirstDegree, int LastDegree, int FirstOrder, int LastOrder>
struct ModelTypes {
  static_assert(model_degree_min <= FirstDegree && FirstDegree <= LastDegree &&
                    LastDegree <= model_degree_max,
                "coart: MODEL_TYPES_DEGREES_MUST_BE_WITHIN_1_TO_8");
  static_assert(model_order_min <= FirstOrder && FirstOrder <= LastOrder &&
                    LastOrder <= model_order_max,
                "coart: MODEL_TYPES_ORDERS_MUST_BE_WITHIN_2_TO_4");
  static constexpr int first_degree = FirstDegree, last_degree = LastDegree;
  static constexpr int first_order = FirstOrder, last_order = LastOrder;
  /// The number of types (instantiations of a visitor).
  static constexpr int size = (LastDegree - FirstDegree + 1) * (LastOrder - FirstOrder + 1);

  static constexpr bool contains(int degree, int order) {
    return FirstDegree <= degree && degree <= LastDegree && FirstOrder <= order &&
           order <= LastOrder;
  }
  /// OptionError naming the range when `degree` or `order` is outside it.
  static void check(int degree, int order) {
    if (degree < FirstDegree || degree > LastDegree)
      throw OptionError("the degree must be " + std::to_string(FirstDegree) + ".." +
                        std::to_string(LastDegree) + ", not " + std::to_string(degree));
    if (order < FirstOrder || order > LastOrder)
      throw OptionError("the order must be " + std::to_string(FirstOrder) + ".." +
                        std::to_string(LastOrder) + ", not " + std::to_string(order));
  }
  /// f.template operator()<Model<Degree<degree>, MaxOrder<order>>>(), after check().
  template <class F>
  static decltype(auto) visit(int degree, int order, F&& f) {
    check(degree, order);
    return detail::visit_model_type_from<FirstDegree, FirstOrder, FirstDegree, LastDegree,
                                         LastOrder>(degree, order, f);
  }
};

/// Every supported model type: degrees 1..8, orders 2..4 (24 types).
using AllModelTypes =
    ModelTypes<model_degree_min, model_degree_max, model_order_min, model_order_max>;

/// A split of the supported model types into parts, each visited in its own translation unit
/// (ModelTypes<...>::visit there); `of` picks the part of a runtime pair:
///
///     using Parts = coart::ModelTypeParts<coart::ModelTypes<1, 4, 2, 4>, coart::ModelTypes<5, 8,
///     2, 4>>; const std::array run = {run_low_degrees, run_high_degrees};  // each in its own .cpp
///     run[Parts::of(degree, order)](job);
template <class... Parts>
struct ModelTypeParts {
  static constexpr std::size_t size = sizeof...(Parts);
  template <std::size_t I>
  using Part = std::tuple_element_t<I, std::tuple<Parts...>>;
  /// The index of the first part that holds (degree, order). OptionError when the pair is not
  /// supported (AllModelTypes::check) or no part holds it.
  static std::size_t of(int degree, int order);
};

/// f.template operator()<Model<Degree<degree>, MaxOrder<order>>>(); OptionError ("the degree
/// must be 1..8, not 9") when the pair is not supported.
template <class F>
decltype(auto) visit_model_type(int degree, int order, F&& f) {
  return AllModelTypes::visit(degree, order, std::forward<F>(f));
}

template <class... Parts>
std::size_t ModelTypeParts<Parts...>::of(int degree, int order) {
  AllModelTypes::check(degree, order);
  std::size_t i = 0, found = size;
  ((found == size && Parts::contains(degree, order) ? found = i : found, ++i), ...);
  if (found == size)
    throw OptionError("degree " + std::to_string(degree) + ", order " + std::to_string(order) +
                      ": no part of the model types holds it");
  return found;
}

}  // namespace coart
