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
/// functions, each prefixed by the macro of its group (COART_PRECOMPILED_IO, _PREP, _LEARN,
/// _EVAL, _SYNTH; for the model types, COART_PRECOMPILED_MODELS_<part> of the part in
/// COART_PRECOMPILED_MODEL_GRID). Each library source defines its groups' macros empty before it
/// includes anything, which makes the list there instantiation definitions; everywhere else they
/// are `extern`, which makes it declarations.

#ifdef COART_PRECOMPILED
#ifndef COART_PRECOMPILED_IO
#define COART_PRECOMPILED_IO extern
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
#ifndef COART_PRECOMPILED_MODELS_ORDER2_LOW
#define COART_PRECOMPILED_MODELS_ORDER2_LOW extern
#endif
#ifndef COART_PRECOMPILED_MODELS_ORDER2_HIGH
#define COART_PRECOMPILED_MODELS_ORDER2_HIGH extern
#endif
#ifndef COART_PRECOMPILED_MODELS_ORDER3_LOW
#define COART_PRECOMPILED_MODELS_ORDER3_LOW extern
#endif
#ifndef COART_PRECOMPILED_MODELS_ORDER3_HIGH
#define COART_PRECOMPILED_MODELS_ORDER3_HIGH extern
#endif
#ifndef COART_PRECOMPILED_MODELS_ORDER4_LOW
#define COART_PRECOMPILED_MODELS_ORDER4_LOW extern
#endif
#ifndef COART_PRECOMPILED_MODELS_ORDER4_HIGH
#define COART_PRECOMPILED_MODELS_ORDER4_HIGH extern
#endif

/// X(D, N, part) for each precompiled model type Model<Degree<D>, MaxOrder<N>>: degrees 1..4 and
/// 5..8 of each order 2..4 are the six parts (one library source each, built in parallel).
#define COART_PRECOMPILED_MODEL_GRID(X)                                                            \
  X(1, 2, ORDER2_LOW)                                                                              \
  X(2, 2, ORDER2_LOW) X(3, 2, ORDER2_LOW) X(4, 2, ORDER2_LOW) X(5, 2, ORDER2_HIGH)                 \
      X(6, 2, ORDER2_HIGH) X(7, 2, ORDER2_HIGH) X(8, 2, ORDER2_HIGH) X(1, 3, ORDER3_LOW)           \
          X(2, 3, ORDER3_LOW) X(3, 3, ORDER3_LOW) X(4, 3, ORDER3_LOW) X(5, 3, ORDER3_HIGH)         \
              X(6, 3, ORDER3_HIGH) X(7, 3, ORDER3_HIGH) X(8, 3, ORDER3_HIGH) X(1, 4, ORDER4_LOW)   \
                  X(2, 4, ORDER4_LOW) X(3, 4, ORDER4_LOW) X(4, 4, ORDER4_LOW) X(5, 4, ORDER4_HIGH) \
                      X(6, 4, ORDER4_HIGH) X(7, 4, ORDER4_HIGH) X(8, 4, ORDER4_HIGH)

/// The prefix of the instantiations for the types of `part`.
#define COART_PRECOMPILED_MODELS(part) COART_PRECOMPILED_MODELS_##part
#endif
