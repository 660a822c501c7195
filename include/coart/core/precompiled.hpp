#pragma once
/// \file precompiled.hpp
/// The optional precompiled mode, as libigl's IGL_STATIC_LIBRARY does it. coart is header-only;
/// a program that links the CMake target coart::precompiled gets COART_PRECOMPILED defined, and
/// then the heavy functions of the pipeline (reading motion and phones, the dataset and its PCA,
/// learning, fitting the blends, evaluation, synthesis, the model file) are only declared in its
/// translation units: their bodies are compiled once, into the static library
/// coart_precompiled. The model types compiled are those of COART_MODEL_GRID (the types
/// visit_model_type visits): Model<Degree<D>, MaxOrder<N>> for D = 1..8, N = 2..4. Same
/// functions, same results; only the build changes.
///
///     target_link_libraries(my_tool PRIVATE coart::precompiled)   # instead of coart::coart
///
/// How it works. A header `coart/<layer>/<name>.hpp` that takes part declares its heavy
/// functions and ends with
///
///     #ifndef COART_PRECOMPILED
///     #include <coart/<layer>/<name>.cpp>
///     #endif
///
/// `<name>.cpp`, beside it, holds their bodies and, under COART_PRECOMPILED, the explicit
/// instantiations the library compiles (for the model types: COART_MODEL_GRID). Header-only, a
/// translation unit sees the bodies as before; precompiled, it sees declarations only (it parses
/// none of the bodies), and each `<name>.cpp` is a source of coart_precompiled. A function with no
/// template parameter of its own is declared `COART_FUNCTION` and defined `COART_FUNCTION_BODY`:
/// header-only a function template with one defaulted parameter nobody names (its body is then
/// compiled only in a translation unit that calls it, not in every one that includes it; called
/// as `f(x)`), precompiled an ordinary function, compiled once; a helper only the bodies use is
/// declared `COART_FUNCTION` where it is defined, in the `.cpp`. A function template a user calls
/// with types of their own (a key-shape type) keeps its body in the header; the types the library
/// compiles for it are declared `extern template` under COART_PRECOMPILED there, and defined in
/// the `.cpp`.
///
/// In the precompiled mode a model type outside the grid links only for the functions whose
/// bodies stay in the headers; build such a program header-only (coart::coart).

#ifdef COART_PRECOMPILED
#define COART_FUNCTION
#define COART_FUNCTION_BODY
#else
#define COART_FUNCTION template <class = void>
#define COART_FUNCTION_BODY template <class>
#endif

/// X(D, N) for each model type the library compiles, Model<Degree<D>, MaxOrder<N>>: D = 1..8 for
/// each max order N = 2..4 (model_degree_min.., model_order_min.. in model/visit_model_type.hpp;
/// a static_assert there checks the two agree). COART_MODEL_DEGREES(X, N): the types of one order,
/// for a source that compiles one function for some orders only.
// clang-format off
#define COART_MODEL_DEGREES(X, N) X(1, N) X(2, N) X(3, N) X(4, N) X(5, N) X(6, N) X(7, N) X(8, N)
#define COART_MODEL_GRID(X) COART_MODEL_DEGREES(X, 2) COART_MODEL_DEGREES(X, 3) COART_MODEL_DEGREES(X, 4)
// clang-format on
