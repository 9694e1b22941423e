// detect/default_models.h: which shipped model a recording's Kinect count picks, where it is looked
// for ($CYLHON_MODELS_DIR), and the error naming the expected path when it is absent.
#include "detect/default_models.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "core/error.h"
#include "support/temp_dir.h"

namespace cylhon {
namespace {

// Sets $CYLHON_MODELS_DIR for one test, restoring it afterwards.
class ModelsDir {
 public:
  explicit ModelsDir(const std::string& path) {
    if (const char* old = std::getenv("CYLHON_MODELS_DIR")) old_ = old;
    setenv("CYLHON_MODELS_DIR", path.c_str(), 1);
  }
  ~ModelsDir() {
    if (old_.empty()) {
      unsetenv("CYLHON_MODELS_DIR");
    } else {
      setenv("CYLHON_MODELS_DIR", old_.c_str(), 1);
    }
  }

 private:
  std::string old_;
};

TEST(DefaultModels, OneKinectPicksTheSingleViewModelMorePickTheCompleteCloudOne) {
  EXPECT_EQ(DefaultModelFor(1), DefaultModelKind::kSingleView);
  for (int kinects : {2, 3, 4, 8}) {
    EXPECT_EQ(DefaultModelFor(kinects), DefaultModelKind::kCompleteCloud) << kinects;
  }
  EXPECT_EQ(DefaultModelFileName(DefaultModelKind::kSingleView), "spc.svm.xz");
  EXPECT_EQ(DefaultModelFileName(DefaultModelKind::kCompleteCloud), "cpc.svm.xz");
}

TEST(DefaultModels, TheEnvironmentNamesTheFolder) {
  testing::TempDir dir("default_models_env");
  const ModelsDir models(dir.path().string());
  EXPECT_EQ(DefaultModelsDir(), dir.path().string());
  std::ofstream(dir.File("spc.svm")) << "svm_type c_svc\n";
  EXPECT_EQ(FindDefaultModel(1), dir.File("spc.svm"));  // uncompressed, put there by hand
  std::ofstream(dir.File("spc.svm.xz")) << "";
  EXPECT_EQ(FindDefaultModel(1), dir.File("spc.svm.xz"));  // the shipped name wins
  std::ofstream(dir.File("cpc.svm.xz")) << "";
  EXPECT_EQ(FindDefaultModel(3), dir.File("cpc.svm.xz"));
}

TEST(DefaultModels, AnAbsentModelIsAnErrorNamingTheExpectedPath) {
  testing::TempDir dir("default_models_absent");
  const ModelsDir models(dir.path().string());
  for (int kinects : {1, 3}) {
    const std::string expected = dir.File(kinects == 1 ? "spc.svm.xz" : "cpc.svm.xz");
    try {
      FindDefaultModel(kinects);
      ADD_FAILURE() << "found a model in an empty folder";
    } catch (const Error& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind(expected + ": ", 0), 0u) << message;
      EXPECT_NE(message.find("make reproduce"), std::string::npos) << message;
      EXPECT_NE(message.find("--model"), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(DefaultModels, WithoutTheEnvironmentTheSourceTreesFolder) {
  const ModelsDir models("");  // set but empty: ignored
  EXPECT_EQ(DefaultModelsDir(), std::string(CYLHON_SOURCE_DIR) + "/models");
}

}  // namespace
}  // namespace cylhon
