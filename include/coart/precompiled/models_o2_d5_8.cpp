// coart::precompiled: learning, the model file, key-shape solving, evaluation and synthesis
// (model_types.inc) for the model types of max order 2 and degrees 5 to 8 (core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_O2_D5_8

#include "model_types.inc"
