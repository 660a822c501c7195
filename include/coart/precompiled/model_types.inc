// The headers whose instantiation lists name the model types (COART_PRECOMPILED_MODEL_GRID):
// included by each models_<part>.cpp after it has defined its part's macro empty.
#include <coart/eval/evaluate.hpp>
#include <coart/io/model_file.hpp>
#include <coart/learn/learner.hpp>
#include <coart/learn/solve_key_shapes.hpp>
#include <coart/synth/synthesize.hpp>
