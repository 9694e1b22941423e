#include "classify/svm_model.h"

#include <svm.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <mutex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "classify/rbf_dots.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "io/xz_file.h"

namespace cylhon {
namespace {

constexpr int kHumanLabel = 1;
constexpr int kObjectLabel = 0;

void Silent(const char*) {}
// libsvm prints training progress on stdout; cylhon's stdout carries results only.
void SilenceLibsvm() { svm_set_print_string_function(&Silent); }

// Appends the non-zero entries of a row (1-based indices) and the terminator.
void AppendNodes(const float* row, int dimension, std::vector<svm_node>* nodes) {
  for (int d = 0; d < dimension; ++d) {
    if (row[d] != 0.0f) nodes->push_back({d + 1, LibsvmValue(row[d])});
  }
  nodes->push_back({-1, 0.0});
}

}  // namespace

double LibsvmValue(float value) {
  // printf's %.8g rounds |value| to 8 significant digits m · 10^-k (m in [1e7, 1e8], round half
  // to even) and strtod returns the double nearest that decimal. Both steps exactly, without the
  // ~0.2 µs of a printf and a strtod per value (a descriptor row has ~1000 non-zero values): for
  // 0 <= k <= 22 (values from 1e-15 to 1e7, every descriptor value) 10^k is exact in double, so
  // t = |value| · 10^k is the exact product within half an ulp, and unless t is that close to a
  // half-integer (or to 1e7, 1e8, where the digit count changes) its rounding is the exact
  // product's; then m / 10^k, one correctly rounded division of exact operands, is strtod's
  // nearest double. Anything else (ties, other magnitudes, non-finite values) goes to printf.
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (value == 0.0f) return static_cast<double>(value);  // "0" or "-0"
  const double x = std::abs(static_cast<double>(value));
  if (x >= 1e-15 && x < 1e7) {
    // floor(log10 x) is floor(e · log10 2) or one more, for x = m · 2^e (m in [1, 2)): the
    // exponent's bits give it without a libm call, and the loop below corrects the one.
    uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    const int binary_exponent = static_cast<int>((bits >> 52) & 0x7FF) - 1023;
    const int decimal_floor = (binary_exponent * 78913) >> 18;  // floor(e · log10 2), |e| < 60
    int k = 7 - decimal_floor;
    for (int attempt = 0; attempt < 2 && k >= 0 && k <= 22; ++attempt) {
      const double t = x * kPowers[k];
      if (t < 1e7) {
        ++k;
        continue;
      }
      if (t >= 1e8) {
        --k;
        continue;
      }
      const double below = std::floor(t);
      const double from_half = std::abs(t - below - 0.5);
      if (from_half <= t * 0x1p-51 || t - 1e7 <= 1e-6) break;  // too close to call: printf
      const double m = t - below > 0.5 ? below + 1 : below;
      const double rounded = m / kPowers[k];
      return value < 0 ? -rounded : rounded;
    }
  }
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.8g", static_cast<double>(value));
  return std::strtod(buffer, nullptr);
}

SvmTrainParams SvmTrainParams::From(const SvmOptions& options) {
  SvmTrainParams params;
  params.kernel = options.kernel;
  params.c = options.c;
  params.gamma = options.gamma;
  params.probability = options.probability;
  params.balance_classes = options.balance_classes;
  params.cache_mb = options.cache_mb;
  params.tolerance = options.tolerance;
  params.shrinking = options.shrinking;
  return params;
}

struct SvmModel::Impl {
  // Training rows: a model from svm_train points into these (its SVs are not copies).
  std::vector<svm_node> nodes;
  std::vector<svm_node*> x;
  std::vector<double> y;
  std::vector<int> weight_label;
  std::vector<double> weight;
  svm_model* model = nullptr;
  int human_index = 0;  // index of label 1 in model->label (libsvm orders labels as first seen)
  // A linear kernel's support vectors collapse to one weight vector: decision = w·x − rho, one
  // dot product per row instead of one per support vector.
  std::vector<double> linear_w;  // empty: not a linear model
  // An RBF kernel's support vectors as one dense matrix (l × the largest feature index, packed by
  // classify/rbf_dots.h), with their squared norms and coefficients: decision =
  // Σ coef_i exp(−γ |s_i − x|²) − rho, with |s_i − x|² = |s_i|² + |x|² − 2 s_i·x and every s_i·x
  // of many rows one pass over the matrix. double,
  // not float: the support vectors are the 8-significant-digit values libsvm saved (not floats),
  // and float's 1e-7 relative rounding of s·x would move the decision value by ~1e-6, where double
  // stays within ~1e-13 of libsvm's own sum of squared differences. Empty: not an RBF model.
  RbfDotsMatrix rbf_sv;
  Eigen::VectorXd rbf_sv_squared;
  Eigen::VectorXd rbf_coef;
  // The matrix is built on the first batch (DenseRbf): `evaluate`, `train` and its grid search score
  // row by row with libsvm and never pay for it (14 MB for the shipped cpc model, 58 MB for spc).
  std::once_flag rbf_once;

  void CollapseLinear() {
    linear_w.clear();
    if (model->param.kernel_type != LINEAR) return;
    int dimension = 0;
    for (int sv = 0; sv < model->l; ++sv)
      for (const svm_node* node = model->SV[sv]; node->index != -1; ++node)
        dimension = std::max(dimension, node->index);
    linear_w.assign(static_cast<size_t>(dimension) + 1, 0.0);  // 1-based like libsvm's indices
    for (int sv = 0; sv < model->l; ++sv)
      for (const svm_node* node = model->SV[sv]; node->index != -1; ++node)
        linear_w[static_cast<size_t>(node->index)] += model->sv_coef[0][sv] * node->value;
  }
  void DensifyRbf() {
    rbf_sv = RbfDotsMatrix();
    rbf_sv_squared.resize(0);
    rbf_coef.resize(0);
    if (model->param.kernel_type != RBF) return;
    int dimension = 0;
    for (int sv = 0; sv < model->l; ++sv) {
      for (const svm_node* node = model->SV[sv]; node->index != -1; ++node) {
        // An index below 1 (not written by cylhon, nor by libsvm's tools from 1-based data) has no
        // column: such a model keeps libsvm's own evaluation.
        if (node->index < 1) return;
        dimension = std::max(dimension, node->index);
      }
    }
    rbf_sv = RbfDotsMatrix(model->l, dimension);
    rbf_sv_squared.resize(model->l);
    rbf_coef.resize(model->l);
    for (int sv = 0; sv < model->l; ++sv) {
      double squared = 0.0;
      for (const svm_node* node = model->SV[sv]; node->index != -1; ++node) {
        rbf_sv.Set(sv, node->index - 1, node->value);
        squared += node->value * node->value;
      }
      rbf_sv_squared[sv] = squared;
      rbf_coef[sv] = model->sv_coef[0][sv];
    }
  }
  // libsvm's decision values (positive for its first label) of `count` rows with the dense support
  // vectors: the value libsvm's svm_predict_values computes, to rounding.
  void RbfFirstLabelDecisions(const float* rows, int count, int dimension, double* out) const {
    const int used = std::min(dimension, rbf_sv.dimension());
    const int l = rbf_sv.rows();
    // The rows as libsvm sees them (LibsvmValue), row after row, the support vectors' width.
    thread_local std::vector<double> x;
    thread_local std::vector<double> x_squared;
    thread_local std::vector<double> dots;
    x.assign(static_cast<size_t>(count) * rbf_sv.dimension(), 0.0);
    x_squared.resize(count);
    for (int r = 0; r < count; ++r) {
      const float* row = rows + static_cast<size_t>(r) * dimension;
      double* x_row = x.data() + static_cast<size_t>(r) * rbf_sv.dimension();
      double squared = 0.0;
      for (int d = 0; d < dimension; ++d) {
        const double value = row[d] != 0.0f ? LibsvmValue(row[d]) : 0.0;
        if (d < used) x_row[d] = value;
        squared += value * value;
      }
      x_squared[r] = squared;
    }
    // dots[r · l + sv] = s_sv · x_r, summed the same way on every CPU (classify/rbf_dots.h).
    dots.resize(static_cast<size_t>(count) * l);
    rbf_sv.Dots(x.data(), count, dots.data());
    const double gamma = model->param.gamma;
    for (int r = 0; r < count; ++r) {
      const double* dot = dots.data() + static_cast<size_t>(r) * l;
      double sum = 0.0;
      for (int sv = 0; sv < l; ++sv) {
        // libsvm sums squared differences, never negative; the expansion can round below 0.
        const double distance_squared =
            std::max(0.0, rbf_sv_squared[sv] + x_squared[r] - 2.0 * dot[sv]);
        sum += rbf_coef[sv] * std::exp(-gamma * distance_squared);
      }
      out[r] = sum - model->rho[0];
    }
  }
  // Whether the model has the dense RBF matrix, building it on the first call (thread-safe).
  bool DenseRbf() {
    std::call_once(rbf_once, [this] { DensifyRbf(); });
    return rbf_sv.rows() > 0;
  }
  // libsvm's decision values of `count` rows.
  void FirstLabelDecisions(const float* rows, int count, int dimension, double* out) {
    if (DenseRbf()) {
      // At most kRbfBatch rows per product: the scratch stays bounded for any count.
      constexpr int kRbfBatch = 256;
      for (int first = 0; first < count; first += kRbfBatch) {
        RbfFirstLabelDecisions(rows + static_cast<size_t>(first) * dimension,
                               std::min(kRbfBatch, count - first), dimension, out + first);
      }
      return;
    }
    for (int r = 0; r < count; ++r)
      out[r] = FirstLabelDecision(rows + static_cast<size_t>(r) * dimension, dimension);
  }
  // Two-class probability of libsvm's first label from its decision value: Platt's sigmoid
  // (sigmoid_predict), clamped to [1e-7, 1 − 1e-7]; with two classes the pairwise coupling of
  // svm_predict_probability returns it unchanged.
  double FirstLabelProbability(double decision) const {
    const double f_ab = decision * model->probA[0] + model->probB[0];
    const double first =
        f_ab >= 0 ? std::exp(-f_ab) / (1.0 + std::exp(-f_ab)) : 1.0 / (1.0 + std::exp(f_ab));
    return std::min(std::max(first, 1e-7), 1 - 1e-7);
  }
  // libsvm's decision value (positive for its first label) of one row: a linear model's dot
  // product, else libsvm's own evaluation (an RBF model's matrix path is for batches,
  // SvmModel::DecisionValues: single rows stay libsvm's bits, which every committed result was
  // computed with).
  double FirstLabelDecision(const float* row, int dimension) const {
    if (!linear_w.empty()) {
      double sum = 0.0;
      const int end = std::min<int>(dimension, static_cast<int>(linear_w.size()) - 1);
      for (int d = 0; d < end; ++d)
        if (row[d] != 0.0f) sum += linear_w[static_cast<size_t>(d) + 1] * LibsvmValue(row[d]);
      return sum - model->rho[0];
    }
    thread_local std::vector<svm_node> nodes;
    nodes.clear();
    AppendNodes(row, dimension, &nodes);
    double decision = 0.0;
    svm_predict_values(model, nodes.data(), &decision);
    return decision;
  }

  ~Impl() {
    if (model != nullptr) svm_free_and_destroy_model(&model);
  }

  void FindHumanIndex(const std::string& where) {
    if (svm_get_svm_type(model) != C_SVC || svm_get_nr_class(model) != 2) {
      throw Error(where +
                  ": not a two-class C-SVC libsvm model (expected a model from cylhon train)");
    }
    int labels[2];
    svm_get_labels(model, labels);
    if (labels[0] == kHumanLabel && labels[1] == kObjectLabel) {
      human_index = 0;
    } else if (labels[1] == kHumanLabel && labels[0] == kObjectLabel) {
      human_index = 1;
    } else {
      throw Error(where + ": model labels are " + std::to_string(labels[0]) + " and " +
                  std::to_string(labels[1]) + " (expected 1 = human and 0 = object)");
    }
  }
};

SvmModel::SvmModel() = default;
SvmModel::~SvmModel() = default;
SvmModel::SvmModel(SvmModel&&) noexcept = default;
SvmModel& SvmModel::operator=(SvmModel&&) noexcept = default;

SvmModel SvmModel::Train(const DescriptorSet& set, const std::vector<size_t>& rows,
                         const SvmTrainParams& params, uint64_t seed) {
  SilenceLibsvm();
  auto impl = std::make_unique<Impl>();
  int humans = 0;
  std::vector<size_t> offsets;
  for (size_t row : rows) {
    CYLHON_CHECK(row < set.rows());
    offsets.push_back(impl->nodes.size());
    AppendNodes(set.Row(row), set.dimension, &impl->nodes);
    const bool human = set.label[row] == kHumanLabel;
    humans += human ? 1 : 0;
    impl->y.push_back(human ? kHumanLabel : kObjectLabel);
  }
  const int objects = static_cast<int>(rows.size()) - humans;
  if (humans == 0 || objects == 0) {
    throw Error("training data: " + std::to_string(humans) + " human and " +
                std::to_string(objects) + " object rows (expected both classes)");
  }
  for (size_t offset : offsets) impl->x.push_back(impl->nodes.data() + offset);

  svm_problem problem;
  problem.l = static_cast<int>(rows.size());
  problem.y = impl->y.data();
  problem.x = impl->x.data();

  svm_parameter parameter = {};
  parameter.svm_type = C_SVC;
  parameter.kernel_type = params.kernel == SvmKernel::kRbf ? RBF : LINEAR;
  parameter.degree = 3;
  parameter.gamma = params.gamma > 0.0 ? params.gamma : 1.0 / std::max(1, set.dimension);
  parameter.coef0 = 0.0;
  parameter.cache_size = params.cache_mb;
  parameter.eps = params.tolerance;
  parameter.C = params.c;
  parameter.nu = 0.5;
  parameter.p = 0.1;
  parameter.shrinking = params.shrinking ? 1 : 0;
  parameter.probability = params.probability ? 1 : 0;
  if (params.balance_classes) {
    // Inverse class frequency, so each class carries half the total cost.
    const double total = static_cast<double>(rows.size());
    impl->weight_label = {kHumanLabel, kObjectLabel};
    impl->weight = {total / (2.0 * humans), total / (2.0 * objects)};
    parameter.nr_weight = 2;
    parameter.weight_label = impl->weight_label.data();
    parameter.weight = impl->weight.data();
  }
  if (const char* problem_text = svm_check_parameter(&problem, &parameter)) {
    throw Error(std::string("[svm]: libsvm refuses the parameters: ") + problem_text);
  }
  // libsvm's probability model shuffles its internal cross-validation with rand().
  std::srand(static_cast<unsigned>(seed ^ (seed >> 32)));
  impl->model = svm_train(&problem, &parameter);
  impl->FindHumanIndex("trained model");
  impl->CollapseLinear();
  SvmModel model;
  model.impl_ = std::move(impl);
  return model;
}

namespace {

// libsvm reads a model from a path only: a compressed model is decompressed into a private
// temporary file, removed again when this goes out of scope.
class DecompressedModelFile {
 public:
  explicit DecompressedModelFile(const std::string& xz_path) {
    const std::string bytes = ReadXzFile(xz_path, size_t{1} << 31);
    std::string pattern = (std::filesystem::temp_directory_path() / "cylhon-model-XXXXXX").string();
    const int fd = mkstemp(pattern.data());
    if (fd < 0) {
      throw Error(xz_path + ": cannot decompress: cannot create a temporary file in " +
                  std::filesystem::temp_directory_path().string() + ": " + std::strerror(errno));
    }
    path_ = pattern;
    size_t written = 0;
    while (written < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error_number = errno;
        ::close(fd);
        throw Error(xz_path + ": cannot decompress into " + path_ + ": " +
                    WriteFailureCause(path_, error_number));
      }
      written += static_cast<size_t>(n);
    }
    ::close(fd);
  }
  ~DecompressedModelFile() {
    if (!path_.empty()) std::remove(path_.c_str());
  }
  DecompressedModelFile(const DecompressedModelFile&) = delete;
  DecompressedModelFile& operator=(const DecompressedModelFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

SvmModel SvmModel::Load(const std::string& path) {
  SilenceLibsvm();
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such model file");
  std::unique_ptr<DecompressedModelFile> decompressed;
  if (IsXzPath(path)) decompressed = std::make_unique<DecompressedModelFile>(path);
  const std::string& libsvm_path = decompressed ? decompressed->path() : path;
  {
    // libsvm complains on stderr about foreign files; refuse them before it reads.
    std::ifstream file(libsvm_path);
    std::string first_word;
    file >> first_word;
    if (first_word != "svm_type")
      throw Error(path + ": not a libsvm model file (expected 'svm_type' first)");
  }
  auto impl = std::make_unique<Impl>();
  impl->model = svm_load_model(libsvm_path.c_str());
  if (impl->model == nullptr) throw Error(path + ": not a libsvm model file");
  impl->FindHumanIndex(path);
  impl->CollapseLinear();
  SvmModel model;
  model.impl_ = std::move(impl);
  return model;
}

void SvmModel::Save(const std::string& path) const {
  CYLHON_CHECK(impl_ != nullptr);
  AtomicOutput output(path);
  errno = 0;
  if (svm_save_model(output.temp_path().c_str(), impl_->model) != 0) {
    ThrowWriteFailure(path, output.temp_path(), errno);  // "<path>: cannot write: <cause>"
  }
  output.Commit();
}

void SvmModel::SetProbabilityModel(const PlattSigmoid& sigmoid) {
  CYLHON_CHECK(impl_ != nullptr);
  svm_model* model = impl_->model;
  CYLHON_CHECK(model->nr_class == 2);
  // libsvm's sigmoid gives P(first label) of the first label's decision value d₁: with the human
  // first, d₁ = f and (a, b) as they are; else d₁ = −f and P(first) = 1 − P(human), which is the
  // sigmoid of (a, −b). libsvm frees both with free().
  if (model->probA == nullptr) model->probA = static_cast<double*>(std::malloc(sizeof(double)));
  if (model->probB == nullptr) model->probB = static_cast<double*>(std::malloc(sizeof(double)));
  CYLHON_CHECK(model->probA != nullptr && model->probB != nullptr);
  model->probA[0] = sigmoid.a;
  model->probB[0] = impl_->human_index == 0 ? sigmoid.b : -sigmoid.b;
  model->param.probability = 1;
}

bool SvmModel::has_probability() const {
  CYLHON_CHECK(impl_ != nullptr);
  return svm_check_probability_model(impl_->model) != 0;
}

int SvmModel::support_vectors() const {
  CYLHON_CHECK(impl_ != nullptr);
  return svm_get_nr_sv(impl_->model);
}

int SvmModel::max_feature_index() const {
  CYLHON_CHECK(impl_ != nullptr);
  int largest = 0;
  for (int sv = 0; sv < impl_->model->l; ++sv) {
    for (const svm_node* node = impl_->model->SV[sv]; node->index != -1; ++node) {
      largest = std::max(largest, node->index);
    }
  }
  return largest;
}

double SvmModel::DecisionValue(const float* row, int dimension) const {
  CYLHON_CHECK(impl_ != nullptr);
  const double decision = impl_->FirstLabelDecision(row, dimension);
  // libsvm's decision value is positive for its first label.
  return impl_->human_index == 0 ? decision : -decision;
}

double SvmModel::LibsvmDecisionValue(const float* row, int dimension) const {
  CYLHON_CHECK(impl_ != nullptr);
  thread_local std::vector<svm_node> nodes;
  nodes.clear();
  AppendNodes(row, dimension, &nodes);
  double decision = 0.0;
  svm_predict_values(impl_->model, nodes.data(), &decision);
  return impl_->human_index == 0 ? decision : -decision;
}

double SvmModel::HumanProbability(const float* row, int dimension) const {
  CYLHON_CHECK(impl_ != nullptr);
  CYLHON_CHECK(has_probability());
  if (!impl_->linear_w.empty()) {
    const double first = impl_->FirstLabelProbability(impl_->FirstLabelDecision(row, dimension));
    return impl_->human_index == 0 ? first : 1.0 - first;
  }
  return LibsvmHumanProbability(row, dimension);
}

double SvmModel::LibsvmHumanProbability(const float* row, int dimension) const {
  CYLHON_CHECK(impl_ != nullptr);
  CYLHON_CHECK(has_probability());
  thread_local std::vector<svm_node> nodes;
  nodes.clear();
  AppendNodes(row, dimension, &nodes);
  double probabilities[2] = {0.0, 0.0};
  svm_predict_probability(impl_->model, nodes.data(), probabilities);
  return probabilities[impl_->human_index];
}

double SvmModel::Score(const float* row, int dimension) const {
  if (has_probability()) return HumanProbability(row, dimension);
  return 1.0 / (1.0 + std::exp(-DecisionValue(row, dimension)));
}

void SvmModel::DecisionValues(const float* rows, int count, int dimension, double* out) const {
  CYLHON_CHECK(impl_ != nullptr);
  CYLHON_CHECK(count >= 0);
  impl_->FirstLabelDecisions(rows, count, dimension, out);
  if (impl_->human_index != 0)
    for (int r = 0; r < count; ++r) out[r] = -out[r];
}

void SvmModel::Scores(const float* rows, int count, int dimension, double* out) const {
  CYLHON_CHECK(impl_ != nullptr);
  CYLHON_CHECK(count >= 0);
  const bool probability = has_probability();
  if (probability && impl_->linear_w.empty() && !impl_->DenseRbf()) {
    for (int r = 0; r < count; ++r)  // no fast path: libsvm's own, row by row
      out[r] = LibsvmHumanProbability(rows + static_cast<size_t>(r) * dimension, dimension);
    return;
  }
  impl_->FirstLabelDecisions(rows, count, dimension, out);  // as Score, from the same values
  for (int r = 0; r < count; ++r) {
    if (probability) {
      const double first = impl_->FirstLabelProbability(out[r]);
      out[r] = impl_->human_index == 0 ? first : 1.0 - first;
    } else {
      const double decision = impl_->human_index == 0 ? out[r] : -out[r];
      out[r] = 1.0 / (1.0 + std::exp(-decision));
    }
  }
}

void WriteLibsvmData(const std::string& path, const DescriptorSet& set,
                     const std::vector<size_t>& rows) {
  AtomicOutput output(path);
  {
    std::FILE* file = std::fopen(output.temp_path().c_str(), "w");
    if (file == nullptr) ThrowWriteFailure(path, output.temp_path(), errno);
    for (size_t row : rows) {
      CYLHON_CHECK(row < set.rows());
      std::fprintf(file, "%d", set.label[row] == kHumanLabel ? kHumanLabel : kObjectLabel);
      const float* values = set.Row(row);
      for (int d = 0; d < set.dimension; ++d) {
        if (values[d] != 0.0f) std::fprintf(file, " %d:%.8g", d + 1, LibsvmValue(values[d]));
      }
      std::fprintf(file, "\n");
    }
    const bool failed = std::ferror(file) != 0;
    if (std::fclose(file) != 0 || failed) ThrowWriteFailure(path, output.temp_path(), errno);
  }
  output.Commit();
}

}  // namespace cylhon
