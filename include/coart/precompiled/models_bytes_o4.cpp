// coart::precompiled: the model file (model_to_bytes, model_from_bytes) for the model types of
// max order 4 (COART_PRECOMPILED_MODEL_GRID in core/precompiled.hpp).
#define COART_PRECOMPILED_MODELS_BYTES(n) COART_DETAIL_BYTES_O##n
#define COART_DETAIL_BYTES_O2 extern  // models_bytes_o2_3.cpp
#define COART_DETAIL_BYTES_O3 extern
#define COART_DETAIL_BYTES_O4

#include <coart/model/model_file.hpp>
