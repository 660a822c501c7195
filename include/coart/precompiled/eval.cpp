// coart::precompiled: the instantiations of evaluation and synthesis apart from the model types:
// metrics, the bootstrap, the evaluation's methods, key sets, visemes (core/precompiled.hpp).
#define COART_PRECOMPILED_EVAL
#define COART_PRECOMPILED_SYNTH

#include <coart/eval/bootstrap.hpp>
#include <coart/eval/channel_metrics.hpp>
#include <coart/eval/evaluate.hpp>
#include <coart/eval/metrics.hpp>
#include <coart/synth/key_set.hpp>
#include <coart/synth/visemes.hpp>
