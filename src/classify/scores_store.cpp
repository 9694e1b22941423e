#include "classify/scores_store.h"

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "io/h5_util.h"

namespace cylhon {
namespace {

void WriteDouble(H5::Group& group, const std::string& name, const std::vector<double>& values) {
  const hsize_t dims[1] = {values.size()};
  H5::DataSpace space(1, dims);
  H5::DataSet dataset =
      group.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space, h5::NoTimes());
  if (!values.empty()) dataset.write(values.data(), H5::PredType::NATIVE_DOUBLE);
}

std::vector<double> ReadDouble(const H5::Group& group, const std::string& path,
                               const std::string& name) {
  if (!group.nameExists(name)) throw Error(path + ": dataset /" + name + " is missing");
  const H5::DataSet dataset = group.openDataSet(name);
  if (dataset.getTypeClass() != H5T_FLOAT) {
    throw Error(path + ": /" + name + " has the wrong type (expected float64)");
  }
  const H5::DataSpace space = dataset.getSpace();
  if (space.getSimpleExtentNdims() != 1)
    throw Error(path + ": /" + name + " must be one-dimensional");
  hsize_t rows = 0;
  space.getSimpleExtentDims(&rows);
  std::vector<double> values(rows);
  if (!values.empty()) dataset.read(values.data(), H5::PredType::NATIVE_DOUBLE);
  return values;
}

}  // namespace

void WriteScores(const std::string& path, const ScoreSet& set) {
  const size_t rows = set.scores.size();
  std::vector<double> score(rows);
  std::vector<int8_t> label(rows), view(rows);
  std::vector<std::string> subject(rows), sample_id(rows);
  std::vector<float> best_hypothesis_deg(rows), frontal_deg(rows);
  std::vector<int64_t> candidate(rows), hypotheses(rows);
  for (size_t i = 0; i < rows; ++i) {
    const CandidateScore& entry = set.scores[i];
    score[i] = entry.score;
    label[i] = static_cast<int8_t>(entry.label);
    view[i] = static_cast<int8_t>(entry.view);
    subject[i] = entry.subject;
    sample_id[i] = entry.sample_id;
    best_hypothesis_deg[i] = entry.best_hypothesis_deg;
    frontal_deg[i] = entry.frontal_deg;
    candidate[i] = entry.candidate;
    hypotheses[i] = entry.hypotheses;
  }
  StoreAttributes attributes = set.attributes;
  attributes["cylhon_store"] = "scores";
  attributes.emplace("git_commit", GitCommit());
  attributes.emplace("cylhon_version", Version());

  h5::WriteFileAtomically(path, [&](H5::H5File& file) {
    WriteDouble(file, "score", score);
    h5::WriteInt8(file, "label", label);
    h5::WriteStrings(file, "subject", subject);
    h5::WriteInt8(file, "view", view);
    h5::WriteStrings(file, "sample_id", sample_id);
    h5::WriteFloat(file, "best_hypothesis_deg", best_hypothesis_deg, {rows});
    h5::WriteFloat(file, "frontal_deg", frontal_deg, {rows});
    h5::WriteInt64(file, "candidate", candidate);
    h5::WriteInt64(file, "hypotheses", hypotheses);
    h5::WriteAttributes(file, attributes);
  });
}

ScoreSet ReadScores(const std::string& path) {
  try {
    H5::H5File file = h5::Open(path);
    ScoreSet set;
    set.attributes = h5::ReadAttributes(file);
    const auto kind = set.attributes.find("cylhon_store");
    if (kind == set.attributes.end() || kind->second != "scores") {
      throw Error(path + ": not a scores store (expected attribute cylhon_store = scores)");
    }
    const std::vector<double> score = ReadDouble(file, path, "score");
    const size_t rows = score.size();
    std::vector<hsize_t> dims;
    const auto label = h5::ReadInt8(file, path, "label");
    const auto subject = h5::ReadStrings(file, path, "subject");
    const auto view = h5::ReadInt8(file, path, "view");
    const auto sample_id = h5::ReadStrings(file, path, "sample_id");
    const auto best_hypothesis_deg = h5::ReadFloat(file, path, "best_hypothesis_deg", &dims);
    h5::CheckRows(path, "best_hypothesis_deg", best_hypothesis_deg.size(), rows);
    const auto frontal_deg = h5::ReadFloat(file, path, "frontal_deg", &dims);
    const auto candidate = h5::ReadInt64(file, path, "candidate");
    const auto hypotheses = h5::ReadInt64(file, path, "hypotheses");
    h5::CheckRows(path, "label", label.size(), rows);
    h5::CheckRows(path, "subject", subject.size(), rows);
    h5::CheckRows(path, "view", view.size(), rows);
    h5::CheckRows(path, "sample_id", sample_id.size(), rows);
    h5::CheckRows(path, "frontal_deg", frontal_deg.size(), rows);
    h5::CheckRows(path, "candidate", candidate.size(), rows);
    h5::CheckRows(path, "hypotheses", hypotheses.size(), rows);
    set.scores.resize(rows);
    for (size_t i = 0; i < rows; ++i) {
      CandidateScore& entry = set.scores[i];
      entry.score = score[i];
      entry.label = label[i];
      entry.view = view[i];
      entry.subject = subject[i];
      entry.sample_id = sample_id[i];
      entry.best_hypothesis_deg = best_hypothesis_deg[i];
      entry.frontal_deg = frontal_deg[i];
      entry.candidate = candidate[i];
      entry.hypotheses = static_cast<int>(hypotheses[i]);
    }
    return set;
  } catch (const H5::Exception& error) {
    throw Error(path + ": HDF5 read failed, file truncated or corrupt (" + error.getDetailMsg() +
                ")");
  }
}

}  // namespace cylhon
