// Eigen views over the library's raw row-major buffers. Included only by this folder's .cc
// files (they are compiled once per x86-64 level, see CMakeLists.txt), never by a
// public header.
#pragma once

#include <Eigen/Core>

namespace lemca::nn {

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using MatrixMap = Eigen::Map<RowMatrix<T>>;
template <typename T>
using ConstMatrixMap = Eigen::Map<const RowMatrix<T>>;

}  // namespace lemca::nn
