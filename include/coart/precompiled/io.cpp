// coart::precompiled: the instantiations of the readers and writers (core/precompiled.hpp).
#define COART_PRECOMPILED_IO

#include <coart/io/beat_json.hpp>
#include <coart/io/eval_json.hpp>
#include <coart/io/gltf.hpp>
#include <coart/io/key_set_json.hpp>
#include <coart/io/model_json.hpp>
#include <coart/io/read.hpp>
#include <coart/io/rhubarb.hpp>
#include <coart/io/rig_targets.hpp>
#include <coart/io/textgrid.hpp>
#include <coart/io/write.hpp>
#include <coart/io/write_animation.hpp>
