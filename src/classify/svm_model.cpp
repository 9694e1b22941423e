#include "classify/svm_model.h"

#include <svm.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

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
  // libsvm's decision value (positive for its first label) of a row.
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
    // libsvm's two-class probability: Platt's sigmoid of the decision value (sigmoid_predict),
    // clamped to [1e-7, 1 − 1e-7]; with two classes the pairwise coupling returns it unchanged.
    const double f_ab =
        impl_->FirstLabelDecision(row, dimension) * impl_->model->probA[0] + impl_->model->probB[0];
    double first =
        f_ab >= 0 ? std::exp(-f_ab) / (1.0 + std::exp(-f_ab)) : 1.0 / (1.0 + std::exp(f_ab));
    first = std::min(std::max(first, 1e-7), 1 - 1e-7);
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
