#pragma once
/// \file data_key_shapes.hpp
/// The key shapes a model's phone means give (learn/key_shapes.hpp records the means), for
/// synthesis and evaluation, and pca_reconstruct(): channel rows through the training PCA. Needs
/// only the model, not the learning code.

#include <coart/core/error.hpp>
#include <coart/core/precompiled.hpp>
#include <coart/model/model.hpp>

#include <Eigen/Core>

namespace coart {

/// Rows about the training mean (#rows by #C, channel space) through the training PCA, back in
/// absolute channel values: mean + (centred B) B^T, B the #C by #dims basis. What the PCA keeps
/// of a key shape or a frame (truncation counts).
COART_FUNCTION Eigen::MatrixXd pca_reconstruct(const ModelInfo::KeyShapes& ks,
                                               const Eigen::MatrixXd& centred);

/// Phone key shapes in channel space from the model's phone means, reconstructed through the
/// training PCA so that truncation counts; a phone never seen in training (no samples, or a mean
/// that is not finite) takes its viseme class's mean, else the mean of all phones. #phones by #C.
COART_FUNCTION Eigen::MatrixXd data_key_shapes(const ModelInfo& info);
}  // namespace coart

#ifndef COART_PRECOMPILED
#include <coart/model/data_key_shapes.cpp>
#endif
