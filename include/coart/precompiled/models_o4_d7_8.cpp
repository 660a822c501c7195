// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis for
// the model types of max order 4 and degrees 7 and 8 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O4_D7_8

#include <coart/eval/evaluate.hpp>
#include <coart/io/model_file.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/solve_key_shapes.hpp>
#include <coart/synth/synthesize.hpp>
