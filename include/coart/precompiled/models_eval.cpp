// coart::precompiled: evaluate<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_EVAL_O2
#define COART_PRECOMPILED_MODELS_EVAL_O3
#define COART_PRECOMPILED_MODELS_EVAL_O4

#include <coart/eval/evaluate.hpp>
