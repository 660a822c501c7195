// coart::precompiled: learn<M> for every precompiled model type
// (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_LEARN(n)  // every order

#include <coart/learn/learner.hpp>
