// coart::precompiled: the instantiations of synthesis apart from the model types: key sets,
// visemes (core/precompiled.hpp).
#define COART_PRECOMPILED_SYNTH

#include <coart/synth/key_set.hpp>
#include <coart/synth/visemes.hpp>
