// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis
// (model_types.inc) for the model types of max order 4 and degrees 3 and 4 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O4_D3_4

#include "model_types.inc"
