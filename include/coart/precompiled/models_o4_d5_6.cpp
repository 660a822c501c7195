// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis for
// the model types of max order 4 and degrees 5 and 6 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O4_D5_6

#include <coart/eval/evaluate.hpp>
#include <coart/io/model_file.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/solve_key_shapes.hpp>
#include <coart/synth/synthesize.hpp>
