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
/// functions, each prefixed by the macro of its group (COART_PRECOMPILED_IO, _PCA, _PREP, _LEARN,
/// _EVAL, _SYNTH; for the model types, COART_PRECOMPILED_MODELS_<part> of the part in
/// COART_PRECOMPILED_MODEL_GRID). Each library source defines its groups' macros empty before it
/// includes anything, which makes the list there instantiation definitions; everywhere else they
/// are `extern`, which makes it declarations.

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
#ifndef COART_PRECOMPILED_MODELS_O2_D1_4
#define COART_PRECOMPILED_MODELS_O2_D1_4 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O2_D5_8
#define COART_PRECOMPILED_MODELS_O2_D5_8 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O3_D1_2
#define COART_PRECOMPILED_MODELS_O3_D1_2 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O3_D3_4
#define COART_PRECOMPILED_MODELS_O3_D3_4 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O3_D5_6
#define COART_PRECOMPILED_MODELS_O3_D5_6 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O3_D7_8
#define COART_PRECOMPILED_MODELS_O3_D7_8 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O4_D1_2
#define COART_PRECOMPILED_MODELS_O4_D1_2 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O4_D3_4
#define COART_PRECOMPILED_MODELS_O4_D3_4 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O4_D5_6
#define COART_PRECOMPILED_MODELS_O4_D5_6 extern
#endif
#ifndef COART_PRECOMPILED_MODELS_O4_D7_8
#define COART_PRECOMPILED_MODELS_O4_D7_8 extern
#endif

/// X(D, N, part) for each precompiled model type Model<Degree<D>, MaxOrder<N>>. Each part is one
/// library source (built in parallel): order 2 in two parts of four degrees (O2_D1_4 is order 2,
/// degrees 1 to 4), orders 3 and 4, which take longer, in four parts of two.
// clang-format off
#define COART_PRECOMPILED_MODEL_GRID(X)                                        \
  X(1, 2, O2_D1_4) X(2, 2, O2_D1_4) X(3, 2, O2_D1_4) X(4, 2, O2_D1_4)          \
  X(5, 2, O2_D5_8) X(6, 2, O2_D5_8) X(7, 2, O2_D5_8) X(8, 2, O2_D5_8)          \
  X(1, 3, O3_D1_2) X(2, 3, O3_D1_2) X(3, 3, O3_D3_4) X(4, 3, O3_D3_4)          \
  X(5, 3, O3_D5_6) X(6, 3, O3_D5_6) X(7, 3, O3_D7_8) X(8, 3, O3_D7_8)          \
  X(1, 4, O4_D1_2) X(2, 4, O4_D1_2) X(3, 4, O4_D3_4) X(4, 4, O4_D3_4)          \
  X(5, 4, O4_D5_6) X(6, 4, O4_D5_6) X(7, 4, O4_D7_8) X(8, 4, O4_D7_8)
// clang-format on

/// The prefix of the instantiations for the types of `part`.
#define COART_PRECOMPILED_MODELS(part) COART_PRECOMPILED_MODELS_##part
#endif
