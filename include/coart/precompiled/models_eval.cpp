// coart::precompiled: evaluate<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_EVAL(n)  // every order

#include <coart/eval/evaluate.hpp>
