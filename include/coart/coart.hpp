#pragma once
/// \file coart.hpp
/// The umbrella header for users: everything coart offers. coart's own headers never include it.

#include <coart/version.hpp>

#include <coart/core/concepts.hpp>
#include <coart/core/error.hpp>
#include <coart/core/nnls.hpp>
#include <coart/core/polynomial.hpp>

#include <coart/phone/alignment.hpp>
#include <coart/phone/phone_set.hpp>
#include <coart/phone/viseme_map.hpp>

#include <coart/prep/motion_track.hpp>

#include <coart/io/read.hpp>
#include <coart/io/write.hpp>
// coart/io/obj_blendshapes.hpp is not included here: it needs tinyobjloader linked.
