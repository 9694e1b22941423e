// cylhon train --descriptors FILE --out model.svm: the libsvm classifier of paper §2.3, with the
// grid search over C and γ (subject-grouped cross-validation on the training data only), and
// model.svm.descriptors beside it (the descriptor layout it was trained on). Owns [svm].
#include <cstdio>
#include <string>
#include <vector>

#include "classify/model_descriptors.h"
#include "classify/svm_options.h"
#include "classify/training.h"
#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/log.h"
#include "core/version.h"
#include "io/stores.h"
#include "io/xz_file.h"

namespace cylhon::cli {
namespace {

int RunTrain(const CommandContext& context) {
  if (!context.args.count("descriptors"))
    throw UsageError("cylhon train: --descriptors is required (see --help)");
  const auto descriptor_paths = context.args["descriptors"].as<std::vector<std::string>>();
  std::string descriptors_path = descriptor_paths.front();
  for (size_t i = 1; i < descriptor_paths.size(); ++i)
    descriptors_path += ", " + descriptor_paths[i];
  const std::string model_path = RequiredArg(context, "out");
  if (IsXzPath(model_path)) {
    throw UsageError("cylhon train: --out " + model_path +
                     ": writes a plain libsvm model; compress it afterwards (xz -k " +
                     model_path.substr(0, model_path.size() - 3) + ")");
  }
  const SvmOptions options = SvmOptionsBinding().Parse(context.config);
  // Several stores (e.g. a dataset's rows, then rows mined by cylhon mine): their rows in turn,
  // laid out alike (the first store's layout is the model's).
  DescriptorSet set = ReadDescriptors(descriptor_paths.front());
  for (size_t i = 1; i < descriptor_paths.size(); ++i) {
    const DescriptorSet more = ReadDescriptors(descriptor_paths[i]);
    CheckSameLayout(DescriptorLayout(more), DescriptorLayout(set), descriptor_paths[i],
                    descriptor_paths.front());
    set.Append(more);
  }
  spdlog::info("train: {} rows of dimension {} from {}", set.rows(), set.dimension,
               descriptors_path);

  TrainSummary summary;
  const SvmModel model = TrainClassifier(set, options, static_cast<uint64_t>(context.run.seed),
                                         context.run.threads, &summary);
  // The model and its layout file are both written under temporary names and renamed one after the
  // other, so a failed run leaves neither.
  AtomicOutput layout_output(ModelLayoutPath(model_path)), model_output(model_path);
  try {
    WriteTextFileAtomically(
        layout_output.temp_path(),
        FormatModelLayout(DescriptorLayout(set), descriptors_path,
                          std::string("cylhon train ") + Version() + ", commit " + GitCommit()));
    model.Save(model_output.temp_path());
  } catch (const Error& error) {
    // The writers name the temporary files; the user knows the outputs by their final names.
    std::string message = error.what();
    for (const AtomicOutput* output : {&layout_output, &model_output}) {
      const size_t at = message.find(output->temp_path());
      if (at != std::string::npos)
        message.replace(at, output->temp_path().size(), output->final_path());
    }
    throw Error(message);
  }
  layout_output.Commit();
  model_output.Commit();

  std::printf("training rows: %d human (true front), %d object (hypotheses), %d subjects\n",
              summary.human_rows, summary.object_rows, summary.subjects);
  if (summary.searched) {
    const char* criterion = options.criterion == GridCriterion::kAuc ? "AUC" : "F1";
    for (const GridPoint& point : summary.grid.points) {
      spdlog::info("grid C={:.6g} gamma={:.6g}: {} {:.4f}", point.c, point.gamma, criterion,
                   point.criterion);
    }
    std::printf("grid search: %zu points, %d subject-grouped folds, best %s %.4f\n",
                summary.grid.points.size(), summary.grid.folds, criterion, summary.grid.criterion);
    if (summary.grid.tied > 1) {
      std::printf(
          "grid search: %d points tied within %g, broken by the smallest C, then the "
          "smallest gamma\n",
          summary.grid.tied, kCriterionTieTolerance);
    }
  }
  const std::string gamma_text = options.kernel == SvmKernel::kRbf
                                     ? ", gamma " + std::to_string(summary.gamma)
                                     : " (linear kernel)";
  std::printf("model: C %.6g%s, %d support vectors%s -> %s\n", summary.c, gamma_text.c_str(),
              model.support_vectors(), model.has_probability() ? ", probability model" : "",
              model_path.c_str());
  if (summary.probability_folds > 0) {
    std::printf("probability model: Platt's sigmoid on %d subject-grouped folds' held-out decision "
                "values, P(human) = 1 / (1 + exp(%.6g f + %.6g))\n",
                summary.probability_folds, summary.platt.a, summary.platt.b);
  }
  std::printf("descriptor layout -> %s\n", ModelLayoutPath(model_path).c_str());
  return 0;
}

const bool kRegistered =
    RegisterCommand({"train",
                     "descriptors.h5 -> libsvm model (grid search over C, gamma)",
                     "cylhon train --descriptors FILE [--descriptors MORE] --out model.svm",
                     [](po::options_description& options) {
                       options.add_options()(
                           "descriptors", po::value<std::vector<std::string>>()->composing(),
                           "descriptors.h5 to train on (repeatable: every store's rows, in turn; "
                           "their layouts must agree)")("out", po::value<std::string>(),
                                                        "the libsvm model file to write");
                     },
                     {},
                     false,
                     RunTrain}) &&
    RegisterSection(SvmOptionsBinding().spec());

}  // namespace
}  // namespace cylhon::cli
