// Row-wise softmax, soft-target cross-entropy (the monitors' loss) and argmax over logits.
// Losses follow one convention throughout this folder: a loss over a chunk of rows returns
// norm · Σ_rows (row loss) and writes dlogits = ∂(returned loss)/∂logits, so chunks of one
// minibatch with norm = 1 / minibatch_rows add up to the minibatch mean and its gradient.
#pragma once

namespace lemca::nn {

// probs (batch, n) = softmax(logits (batch, n)) per row; probs may alias logits.
template <typename T>
void Softmax(const T* logits, int batch, int n, T* probs);

// Σ_rows -Σ_k target_k log softmax(logits)_k, times norm. targets (batch, n) are
// probability rows (soft labels); dlogits (batch, n) = norm (softmax · Σ_k target_k - target)
// unless null.
template <typename T>
double SoftmaxCrossEntropy(const T* logits, const T* targets, int batch, int n, T norm, T* dlogits);

// index (batch) of each row's largest logit; ties go to the lowest index.
template <typename T>
void Argmax(const T* logits, int batch, int n, int* index);

}  // namespace lemca::nn
