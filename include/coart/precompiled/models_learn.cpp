// coart::precompiled: learn<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_LEARN_O2
#define COART_PRECOMPILED_MODELS_LEARN_O3
#define COART_PRECOMPILED_MODELS_LEARN_O4

#include <coart/learn/learner.hpp>
