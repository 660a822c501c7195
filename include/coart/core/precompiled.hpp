#pragma once
/// \file precompiled.hpp
/// The optional precompiled mode (libigl's IGL_STATIC_LIBRARY is the model). coart is
/// header-only; a program that links the CMake target coart::precompiled gets COART_PRECOMPILED
/// defined, and then the heavy functions of the pipeline (reading motion and phones, the dataset
/// and its PCA, learning, fitting the blends, evaluation, synthesis, the model file) are declared
/// `extern template` in each of its translation units and compiled once, into the static library
/// coart_precompiled (the sources in coart/precompiled/), instead of in every translation unit
/// that calls them. The model types compiled are those of visit_model_type: Model<Degree<D>,
/// MaxOrder<N>> for D = 1..8, N = 2..4. Same functions, same results; only the build changes.
///
///     target_link_libraries(my_tool PRIVATE coart::precompiled)   # instead of coart::coart
///
/// How it works: each header that takes part ends with the explicit instantiations of its
/// functions, each prefixed by the macro of its group (COART_PRECOMPILED_IO: the readers and
/// writers and the model file's untyped parts; _PCA, _PREP, _LEARN, _EVAL, _SYNTH; for the model
/// types of COART_PRECOMPILED_MODEL_GRID, COART_PRECOMPILED_MODELS(function, order)). Each library
/// source defines its groups' macros empty before it includes anything, which makes the list
/// there instantiation definitions; everywhere else they are `extern`, which makes it
/// declarations.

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

/// X(D, N) for each precompiled model type Model<Degree<D>, MaxOrder<N>>.
// clang-format off
#define COART_PRECOMPILED_MODEL_GRID(X)                                        \
  X(1, 2) X(2, 2) X(3, 2) X(4, 2) X(5, 2) X(6, 2) X(7, 2) X(8, 2)              \
  X(1, 3) X(2, 3) X(3, 3) X(4, 3) X(5, 3) X(6, 3) X(7, 3) X(8, 3)              \
  X(1, 4) X(2, 4) X(3, 4) X(4, 4) X(5, 4) X(6, 4) X(7, 4) X(8, 4)
// clang-format on

/// The prefix of the instantiations of function `fn` (LEARN: learn; BYTES: model_to_bytes and
/// model_from_bytes; SOLVE: solve_key_shapes; EVAL: evaluate; SYNTH: synthesize) for the model
/// types of max order `n`: COART_PRECOMPILED_MODELS_<fn>(n), `extern` unless a library source
/// defines it. Each library source compiles one function for every type (the model file: some
/// orders), because the types of one function share most of their instantiations (the n-gram
/// tables and relations of each order, the planner, the renderer): that split builds in half the
/// time of a split by type.
#define COART_PRECOMPILED_MODELS(fn, n) COART_PRECOMPILED_MODELS_##fn(n)
#endif
