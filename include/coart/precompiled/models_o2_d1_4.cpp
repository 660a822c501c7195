// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis
// (model_types.inc) for the model types of max order 2 and degrees 1 to 4 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O2_D1_4

#include "model_types.inc"
