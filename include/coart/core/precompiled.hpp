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
/// as `f(x)`), precompiled an ordinary function, compiled once. A function template a user calls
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

// The older scheme (extern instantiation lists in the headers, group macros defined by the
// sources in coart/precompiled/), while headers move to the one above.
#ifdef COART_PRECOMPILED
#ifndef COART_PRECOMPILED_IO
#define COART_PRECOMPILED_IO extern
#endif
#ifndef COART_PRECOMPILED_PCA
#define COART_PRECOMPILED_PCA extern
#endif
#ifndef COART_PRECOMPILED_PREP
#define COART_PRECOMPILED_PREP extern
#endif
#ifndef COART_PRECOMPILED_LEARN
#define COART_PRECOMPILED_LEARN extern
#endif
#ifndef COART_PRECOMPILED_EVAL
#define COART_PRECOMPILED_EVAL extern
#endif
#ifndef COART_PRECOMPILED_SYNTH
#define COART_PRECOMPILED_SYNTH extern
#endif
#ifndef COART_PRECOMPILED_MODELS_LEARN
#define COART_PRECOMPILED_MODELS_LEARN(n) extern
#endif
#ifndef COART_PRECOMPILED_MODELS_BYTES
#define COART_PRECOMPILED_MODELS_BYTES(n) extern
#endif
#ifndef COART_PRECOMPILED_MODELS_SOLVE
#define COART_PRECOMPILED_MODELS_SOLVE(n) extern
#endif
#ifndef COART_PRECOMPILED_MODELS_EVAL
#define COART_PRECOMPILED_MODELS_EVAL(n) extern
#endif
#ifndef COART_PRECOMPILED_MODELS_SYNTH
#define COART_PRECOMPILED_MODELS_SYNTH(n) extern
#endif

#define COART_PRECOMPILED_MODEL_GRID(X) COART_MODEL_GRID(X)

/// The prefix of the instantiations of function `fn` (LEARN: learn; BYTES: model_to_bytes and
/// model_from_bytes; SOLVE: solve_key_shapes; EVAL: evaluate; SYNTH: synthesize) for the model
/// types of max order `n`: COART_PRECOMPILED_MODELS_<fn>(n), `extern` unless a library source
/// defines it. Each library source compiles one function for every type (the model file: some
/// orders), because the types of one function share most of their instantiations (the n-gram
/// tables and relations of each order, the planner, the renderer): that split builds in half the
/// time of a split by type.
#define COART_PRECOMPILED_MODELS(fn, n) COART_PRECOMPILED_MODELS_##fn(n)
#endif
