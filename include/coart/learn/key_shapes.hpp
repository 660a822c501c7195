#pragma once
/// \file key_shapes.hpp
/// Data-driven key shapes: each phone's mean sample in the training channel space (the paper's
/// key shapes come from an animator; these are what the data says, for evaluation and defaults).
/// data_key_shapes (model/data_key_shapes.hpp) turns them into the key shapes a synthesis blends.

#include <coart/core/precompiled.hpp>
#include <coart/learn/dataset.hpp>
#include <coart/model/data_key_shapes.hpp>
#include <coart/model/model.hpp>

namespace coart {

/// Phone means of the sample frames of every utterance (lag applied), with the PCA basis.
/// Phones never sampled get NaN rows and count 0.
COART_FUNCTION ModelInfo::KeyShapes phone_mean_key_shapes(const Dataset& ds, double lag,
                                                          std::size_t phone_count);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/learn/key_shapes.cpp>
#endif
