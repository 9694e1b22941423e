// A trained libsvm C-SVC model (human = label 1, object = label 0), saved in libsvm's own text
// format so Debian's svm-predict reads it. libsvm types stay inside svm_model.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "classify/platt.h"
#include "classify/svm_options.h"
#include "io/stores.h"

namespace cylhon {

/// \brief The libsvm parameters of one training run (after any grid search).
struct SvmTrainParams {
  SvmKernel kernel = SvmKernel::kRbf;
  double c = 1.0;
  double gamma = 0.0;  // 0: 1 / dimension
  bool probability = true;
  bool balance_classes = true;
  double cache_mb = 200.0;
  double tolerance = 1e-3;
  bool shrinking = true;

  /// \brief The parameters in `options` (c and gamma as given there).
  static SvmTrainParams From(const SvmOptions& options);
};

/// \brief The value libsvm sees for a descriptor entry: rounded to the 8 significant digits libsvm
/// saves support vectors with, so a saved and reloaded model scores exactly as the trained one.
double LibsvmValue(float value);

class SvmModel {
 public:
  SvmModel();
  ~SvmModel();
  SvmModel(SvmModel&&) noexcept;
  SvmModel& operator=(SvmModel&&) noexcept;

  /// \brief Trains on `rows` of `set`: label 1 is the human class, every other label the object
  /// class. libsvm's probability model draws with rand(); it is seeded with `seed` first. Throws
  /// cylhon::Error when the rows hold a single class or libsvm refuses the parameters.
  static SvmModel Train(const DescriptorSet& set, const std::vector<size_t>& rows,
                        const SvmTrainParams& params, uint64_t seed);
  /// \brief Reads a libsvm model file, or an xz-compressed one when `path` ends in ".xz" (as the
  /// shipped models/ are); throws cylhon::Error naming `path` when it is not one, or not a
  /// two-class model with labels 0 and 1.
  static SvmModel Load(const std::string& path);
  /// \brief Writes the model in libsvm's format to `path` atomically (temporary name, then rename).
  void Save(const std::string& path) const;

  bool empty() const { return impl_ == nullptr; }
  bool has_probability() const;
  /// \brief Replaces the probability model by `sigmoid` (P(human) of DecisionValue), stored as
  /// libsvm's probA / probB so svm-predict -b 1 and a reloaded model give the same P(human).
  void SetProbabilityModel(const PlattSigmoid& sigmoid);
  int support_vectors() const;
  /// \brief The largest 1-based feature index any support vector uses (0 without support vectors):
  /// descriptors of a smaller dimension cannot be what the model was trained on.
  int max_feature_index() const;
  /// \brief The decision value of one descriptor row; > 0 means human. A linear model computes it
  /// as one dot product with its support vectors collapsed into a weight vector (libsvm's value to
  /// rounding); an RBF model with libsvm's own evaluation (LibsvmDecisionValue, the same bits).
  double DecisionValue(const float* row, int dimension) const;
  /// \brief DecisionValue of `count` rows of `dimension` floats each (rows[r · dimension ..]) into
  /// out[0 .. count). For an RBF model the rows are one matrix product with the support vectors,
  /// K = S · Xᵀ, then exp(−γ (|s|² + |x|² − 2 s·x)): scoring a candidate's hypotheses or a frame's
  /// cells together reads the support vectors once instead of once per row. Each s·x is summed in
  /// one fixed order (classify/rbf_dots.h), so a row's value has the same bits on every CPU and in
  /// any batch. Within ~1e-13 of libsvm's value (its order of summation differs): `detect` scores
  /// so; the experiments and `evaluate` score row by row with libsvm's bits.
  void DecisionValues(const float* rows, int count, int dimension, double* out) const;
  /// \brief libsvm's own evaluation (svm_predict_values), the reference of the linear fast path.
  double LibsvmDecisionValue(const float* row, int dimension) const;
  /// \brief P(human) of one descriptor row (libsvm -b 1); needs has_probability().
  double HumanProbability(const float* row, int dimension) const;
  /// \brief libsvm's own svm_predict_probability, the reference of the linear fast path.
  double LibsvmHumanProbability(const float* row, int dimension) const;
  /// \brief P(human) when the model has a probability model, else the decision value mapped through
  /// a logistic (so 0.5 is still the decision boundary).
  double Score(const float* row, int dimension) const;
  /// \brief Score of `count` rows (laid out as for DecisionValues) into out[0 .. count), with the
  /// same batched evaluation.
  void Scores(const float* rows, int count, int dimension, double* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief Writes `rows` of `set` as a libsvm data file ("label index:value ..."; label 1 human, 0
/// otherwise; values as LibsvmValue), e.g. for svm-predict.
void WriteLibsvmData(const std::string& path, const DescriptorSet& set,
                     const std::vector<size_t>& rows);

}  // namespace cylhon
