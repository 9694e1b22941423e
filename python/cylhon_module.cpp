// The Python module `cylhon` (docs/python.md): cylhon's stores as NumPy arrays without h5py, the
// descriptor of one candidate, and the detector of `cylhon detect`, all by the library's own code.
//
//   import cylhon
//   store = cylhon.read_descriptors("descriptors.h5")   # store["descriptors"]: float32 [N, D]
//   rows = cylhon.describe(points, normals)              # float32 [hypotheses, D]
//   detections = cylhon.Detector().detect("recording")   # the rows of detections.csv
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "classify/scores_store.h"
#include "classify/svm_model.h"
#include "cli/model_layout.h"
#include "core/config.h"
#include "core/error.h"
#include "cpc/reconstruct.h"
#include "descriptor/describe.h"
#include "detect/default_models.h"
#include "detect/detect.h"
#include "io/calibration_file.h"
#include "io/oni.h"
#include "io/recording.h"
#include "io/stores.h"

namespace py = pybind11;

namespace cylhon {
namespace {

// A NumPy array of `values` with `shape` (a copy: the array owns its memory).
template <typename T>
py::array_t<T> ToArray(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> array(shape);
  if (!values.empty()) std::memcpy(array.mutable_data(), values.data(), values.size() * sizeof(T));
  return array;
}

template <typename T>
py::array_t<T> ToArray(const std::vector<T>& values) {
  return ToArray(values, {static_cast<py::ssize_t>(values.size())});
}

py::dict ToDict(const StoreAttributes& attributes) {
  py::dict dict;
  for (const auto& [key, value] : attributes) dict[py::str(key)] = py::str(value);
  return dict;
}

// [M, 3] float32 of the points of every candidate, one after the other.
py::array_t<float> Stack(const std::vector<Eigen::Vector3f>& points) {
  py::array_t<float> array({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto out = array.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    for (int c = 0; c < 3; ++c) out(i, c) = points[i][c];
  }
  return array;
}

py::dict CandidatesDict(const std::string& path) {
  const CandidateSet set = ReadCandidates(path);
  std::vector<Eigen::Vector3f> points, normals;
  std::vector<int64_t> offsets = {0};
  std::vector<int8_t> view, label;
  std::vector<float> frontal_deg;
  std::vector<std::string> sample_id, subject;
  for (const Candidate& candidate : set.candidates) {
    points.insert(points.end(), candidate.points_in_world.begin(), candidate.points_in_world.end());
    normals.insert(normals.end(), candidate.normals_in_world.begin(),
                   candidate.normals_in_world.end());
    offsets.push_back(static_cast<int64_t>(points.size()));
    view.push_back(static_cast<int8_t>(candidate.view));
    label.push_back(static_cast<int8_t>(candidate.label));
    frontal_deg.push_back(candidate.frontal_deg);
    sample_id.push_back(candidate.sample_id);
    subject.push_back(candidate.subject);
  }
  py::dict dict;
  dict["points"] = Stack(points);
  dict["normals"] = Stack(normals);
  dict["offsets"] = ToArray(offsets);
  dict["view"] = ToArray(view);
  dict["label"] = ToArray(label);
  dict["frontal_deg"] = ToArray(frontal_deg);
  dict["sample_id"] = sample_id;
  dict["subject"] = subject;
  dict["attributes"] = ToDict(set.attributes);
  return dict;
}

py::dict DescriptorsDict(const std::string& path) {
  const DescriptorSet set = ReadDescriptors(path);
  py::dict dict;
  dict["dimension"] = set.dimension;
  dict["descriptors"] = ToArray(set.descriptors, {static_cast<py::ssize_t>(set.rows()),
                                                  static_cast<py::ssize_t>(set.dimension)});
  dict["label"] = ToArray(set.label);
  dict["subject"] = set.subject;
  dict["view"] = ToArray(set.view);
  dict["hypothesis_deg"] = ToArray(set.hypothesis_deg);
  dict["true_front"] = ToArray(set.true_front);
  dict["frontal_deg"] = ToArray(set.frontal_deg);
  dict["sample_id"] = set.sample_id;
  dict["candidate"] = ToArray(set.candidate);
  dict["attributes"] = ToDict(set.attributes);
  return dict;
}

py::dict ScoresDict(const std::string& path) {
  const ScoreSet set = ReadScores(path);
  std::vector<double> score;
  std::vector<int8_t> label, view;
  std::vector<float> best_hypothesis_deg, frontal_deg;
  std::vector<int64_t> candidate, hypotheses;
  std::vector<std::string> subject, sample_id;
  for (const CandidateScore& row : set.scores) {
    score.push_back(row.score);
    label.push_back(static_cast<int8_t>(row.label));
    view.push_back(static_cast<int8_t>(row.view));
    best_hypothesis_deg.push_back(row.best_hypothesis_deg);
    frontal_deg.push_back(row.frontal_deg);
    candidate.push_back(row.candidate);
    hypotheses.push_back(row.hypotheses);
    subject.push_back(row.subject);
    sample_id.push_back(row.sample_id);
  }
  py::dict dict;
  dict["score"] = ToArray(score);
  dict["label"] = ToArray(label);
  dict["subject"] = subject;
  dict["sample_id"] = sample_id;
  dict["view"] = ToArray(view);
  dict["best_hypothesis_deg"] = ToArray(best_hypothesis_deg);
  dict["frontal_deg"] = ToArray(frontal_deg);
  dict["candidate"] = ToArray(candidate);
  dict["hypotheses"] = ToArray(hypotheses);
  dict["attributes"] = ToDict(set.attributes);
  return dict;
}

py::dict CalibrationDict(const Calibration& calibration) {
  py::list kinects;
  for (const KinectCalibration& kinect : calibration.kinects) {
    const Intrinsics& in = kinect.intrinsics;
    py::dict dict;
    dict["fx"] = in.fx;
    dict["fy"] = in.fy;
    dict["cx"] = in.cx;
    dict["cy"] = in.cy;
    dict["width"] = in.width;
    dict["height"] = in.height;
    const Eigen::Matrix4d world_from_kinect = kinect.world_from_kinect.ToMatrix();
    py::array_t<double> matrix({4, 4});
    auto out = matrix.mutable_unchecked<2>();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) out(r, c) = world_from_kinect(r, c);
    }
    dict["world_from_kinect"] = matrix;
    kinects.append(dict);
  }
  py::dict dict;
  dict["kinects"] = kinects;
  dict["provenance"] = calibration.provenance;
  return dict;
}

py::dict CalibrationFileDict(const std::string& path) {
  return CalibrationDict(ReadCalibration(path));
}

py::dict RecordingDict(const std::string& recording) {
  const RecordingInfo info = ReadRecordingInfo(recording);
  py::dict dict;
  dict["kinect_count"] = info.kinect_count;
  dict["width"] = info.width;
  dict["height"] = info.height;
  dict["fps"] = info.fps;
  dict["has_oni"] = info.has_oni;
  dict["has_pcd"] = info.has_pcd;
  dict["sessions"] = info.sessions;
  dict["has_calibration_target"] = info.has_calibration_target;
  dict["provenance"] = info.provenance;
  const std::string calibration_path = RecordingCalibrationPath(recording);
  dict["calibration_path"] = calibration_path;
  dict["calibration"] = CalibrationDict(ReadCalibration(calibration_path));
  return dict;
}

// One Kinect's frames of one session (sessions/<session>/kinect<kinect>.oni), as ReadOni reads
// them.
py::dict DepthDict(const std::string& recording, const std::string& session, int kinect) {
  const std::string path = SessionOniPath(recording, session, kinect);
  OniStreamInfo stream;
  std::vector<OniFrame> frames;
  {
    py::gil_scoped_release release;
    frames = ReadOni(path, &stream);
  }
  const py::ssize_t count = static_cast<py::ssize_t>(frames.size());
  const size_t pixels = size_t(stream.width) * size_t(stream.height);
  py::array_t<uint16_t> depth({count, py::ssize_t{stream.height}, py::ssize_t{stream.width}});
  std::vector<int64_t> timestamps;
  const bool with_rgb = !frames.empty() && !frames[0].rgb.empty();
  py::object rgb = py::none();
  py::array_t<uint8_t> rgb_array;
  if (with_rgb) {
    rgb_array = py::array_t<uint8_t>(
        {count, py::ssize_t{stream.height}, py::ssize_t{stream.width}, py::ssize_t{3}});
    rgb = rgb_array;
  }
  for (py::ssize_t f = 0; f < count; ++f) {
    const OniFrame& frame = frames[f];
    if (frame.depth_mm.size() != pixels) throw Error(path + ": a depth frame of the wrong size");
    std::memcpy(depth.mutable_data(f), frame.depth_mm.data(), pixels * sizeof(uint16_t));
    if (with_rgb) {
      if (frame.rgb.size() != pixels * 3) throw Error(path + ": a colour frame of the wrong size");
      std::memcpy(rgb_array.mutable_data(f), frame.rgb.data(), pixels * 3);
    }
    timestamps.push_back(static_cast<int64_t>(frame.timestamp_us));
  }
  py::dict dict;
  dict["path"] = path;
  dict["depth_mm"] = depth;
  dict["rgb"] = rgb;
  dict["timestamp_us"] = ToArray(timestamps);
  dict["fps"] = stream.fps;
  return dict;
}

// --config as the CLI reads it: the defaults, overridden by the file's values. The sections the
// module uses are checked key by key (an unknown key names the file and line); the others (e.g.
// [dataset] of a dataset config) are left alone.
Config LoadConfig(const std::optional<std::string>& path,
                  const std::vector<const SectionSpec*>& sections) {
  if (!path) return Config();
  Config config = Config::Load(*path);
  for (const auto& [section, keys] : config.sections()) {
    for (const SectionSpec* spec : sections) {
      if (spec->name != section) continue;
      for (const auto& [key, value] : keys) {
        if (spec->Find(key) == nullptr)
          throw Error(value.Where() + ": [" + section + "] " + key + ": unknown key");
      }
    }
  }
  return config;
}

// N x 3 float32 (any float array NumPy can convert) -> points.
std::vector<Eigen::Vector3f> ToPoints(
    const py::array_t<float, py::array::c_style | py::array::forcecast>& array, const char* name) {
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw py::value_error(std::string(name) + " must be an N x 3 array");
  std::vector<Eigen::Vector3f> points(array.shape(0));
  auto in = array.unchecked<2>();
  for (py::ssize_t i = 0; i < array.shape(0); ++i) points[i] = {in(i, 0), in(i, 1), in(i, 2)};
  return points;
}

// One candidate described as `cylhon describe` describes it: DescribeCandidates on a set of it
// alone, labelled -1 (so no true-front row), of a view [descriptor] views selects.
py::array_t<float> Describe(
    const py::array_t<float, py::array::c_style | py::array::forcecast>& points,
    const std::optional<py::array_t<float, py::array::c_style | py::array::forcecast>>& normals,
    const std::optional<std::string>& config_path) {
  if (!normals) {
    throw py::value_error(
        "describe: normals are needed (N x 3, unit, towards the sensor), e.g. a candidate's "
        "from read_candidates");
  }
  const Config config = LoadConfig(config_path, {&DescriptorOptionsBinding().spec()});
  const DescriptorOptions options = DescriptorOptionsBinding().Parse(config);
  const std::string problem = options.Check();
  if (!problem.empty()) throw Error("[descriptor]: " + problem);
  CandidateSet set;
  Candidate candidate;
  candidate.points_in_world = ToPoints(points, "points");
  candidate.normals_in_world = ToPoints(*normals, "normals");
  candidate.view = options.views == DescribeViews::kSingle ? 1 : -1;
  set.candidates.push_back(std::move(candidate));
  const DescriptorSet rows = DescribeCandidates(set, options, {}, nullptr, "describe");
  return ToArray(rows.descriptors, {static_cast<py::ssize_t>(rows.rows()),
                                    static_cast<py::ssize_t>(options.dimension())});
}

std::vector<double> Hypotheses(const std::optional<std::string>& config_path) {
  const Config config = LoadConfig(config_path, {&DescriptorOptionsBinding().spec()});
  return HypothesisAngles(DescriptorOptionsBinding().Parse(config));
}

// `cylhon detect` without its files: the same options, model choice, layout check and scorer.
class Detector {
 public:
  Detector(std::optional<std::string> model, const std::optional<std::string>& config_path,
           const std::string& method)
      : model_path_(std::move(model)), method_(ParseDetectMethod(method)) {
    const Config config =
        LoadConfig(config_path, {&ReconstructOptionsBinding().spec(),
                                 &DescriptorOptionsBinding().spec(), &ScanOptionsBinding().spec()});
    reconstruct_ = ReconstructOptionsBinding().Parse(config);
    descriptor_ = DescriptorOptionsBinding().Parse(config);
    scan_ = ScanOptionsBinding().Parse(config);
    if (model_path_ && DetectMethodNeedsModel(method_)) LoadModel(*model_path_);
  }

  std::vector<DetectionRow> Rows(const std::string& recording,
                                 const std::optional<std::string>& calibration_path) {
    const std::string calibration_name =
        calibration_path ? *calibration_path : RecordingCalibrationPath(recording);
    const Calibration calibration = ReadCalibration(calibration_name);
    std::shared_ptr<const SvmModel> model;
    if (DetectMethodNeedsModel(method_)) {
      // Without a model: the shipped one for the recording's Kinect count, as cylhon detect.
      const std::string path =
          model_path_ ? *model_path_ : FindDefaultModel(ReadRecordingInfo(recording).kinect_count);
      if (path != loaded_path_) LoadModel(path);
      model = model_;
    }
    CylinderBatchScorer scorer = [model](const float* rows, int count, int dimension,
                                         double* scores) {
      model->Scores(rows, count, dimension, scores);
    };
    py::gil_scoped_release release;
    return DetectInRecording(recording, calibration, calibration_name, reconstruct_, descriptor_,
                             scan_, method_, scorer);
  }

  // The rows of detections.csv, each (session, frame, x_m, y_m, score, facing_deg, method).
  py::list Detect(const std::string& recording,
                  const std::optional<std::string>& calibration_path) {
    py::list list;
    for (const DetectionRow& row : Rows(recording, calibration_path)) {
      list.append(py::make_tuple(row.session, row.frame, row.detection.x_m, row.detection.y_m,
                                 row.detection.score, row.detection.facing_deg,
                                 DetectMethodName(row.method)));
    }
    return list;
  }

  std::string DetectCsv(const std::string& recording,
                        const std::optional<std::string>& calibration_path) {
    return FormatDetectionsCsv(Rows(recording, calibration_path));
  }

  std::string model_path() const { return loaded_path_; }
  std::string method() const { return DetectMethodName(method_); }

 private:
  void LoadModel(const std::string& path) {
    auto model = std::make_shared<SvmModel>(SvmModel::Load(path));
    cli::CheckModelLayout(*model, path, descriptor_);
    model_ = std::move(model);
    loaded_path_ = path;
  }

  std::optional<std::string> model_path_;
  DetectMethod method_;
  ReconstructOptions reconstruct_;
  DescriptorOptions descriptor_;
  ScanOptions scan_;
  std::shared_ptr<const SvmModel> model_;
  std::string loaded_path_;
};

}  // namespace
}  // namespace cylhon

PYBIND11_MODULE(cylhon, module) {
  using namespace cylhon;
  module.doc() =
      "cylhon from Python: the stores as NumPy arrays (read_candidates, read_descriptors,\n"
      "read_scores), a recording's calibration and depth frames (read_recording,\n"
      "read_calibration, read_depth), one candidate's descriptor rows (describe, hypotheses) and\n"
      "the detector of `cylhon detect` (Detector). config: an .ini path as the CLI's --config, or\n"
      "None for the defaults. Errors are RuntimeError with cylhon's one-line message naming the\n"
      "file. See docs/python.md.";
  module.def("read_candidates", &CandidatesDict, py::arg("path"),
             "candidates.h5 -> dict: points, normals (float32 [M, 3], every candidate's one after "
             "the other), offsets (int64 [K+1]: candidate i is rows offsets[i]:offsets[i+1]), "
             "view, label (int8 [K]), frontal_deg (float32 [K]), sample_id, subject (lists of "
             "str), attributes (dict of str).");
  module.def("read_descriptors", &DescriptorsDict, py::arg("path"),
             "descriptors.h5 -> dict: descriptors (float32 [N, D]), dimension, label, view, "
             "true_front (int8 [N]), hypothesis_deg, frontal_deg (float32 [N]), candidate (int64 "
             "[N]), subject, sample_id (lists of str), attributes.");
  module.def("read_scores", &ScoresDict, py::arg("path"),
             "scores.h5 -> dict: score (float64 [K]), label, view (int8), best_hypothesis_deg, "
             "frontal_deg (float32), candidate, hypotheses (int64), subject, sample_id, "
             "attributes.");
  module.def("read_calibration", &CalibrationFileDict, py::arg("path"),
             "A calibration file -> dict: kinects (list, Kinect 1 first, of dicts: fx, fy, cx, cy, "
             "width, height, world_from_kinect float64 [4, 4]), provenance.");
  module.def("read_recording", &RecordingDict, py::arg("recording"),
             "A recording folder -> dict: recording.ini's kinect_count, width, height, fps, "
             "has_oni, has_pcd, sessions, has_calibration_target, provenance, and the calibration "
             "cylhon detect uses (calibration_path, calibration as read_calibration).");
  module.def("read_depth", &DepthDict, py::arg("recording"), py::arg("session"), py::arg("kinect"),
             "Kinect `kinect`'s (1-based) frames of a session from its ONI file -> dict: depth_mm "
             "(uint16 [frames, height, width], 0 = no depth), rgb (uint8 [frames, height, width, "
             "3] or None), timestamp_us (int64 [frames]), fps, path.");
  module.def("describe", &Describe, py::arg("points"), py::arg("normals") = py::none(),
             py::arg("config") = py::none(),
             "The descriptor rows of one candidate (points, normals: N x 3, world frame, metres), "
             "one per orientation hypothesis (hypotheses(config)), as `cylhon describe` writes "
             "them: float32 [hypotheses, D]; 0 rows when fewer than [descriptor] min_points "
             "points lie inside the cylinder.");
  module.def("hypotheses", &Hypotheses, py::arg("config") = py::none(),
             "The hypothesis azimuths (degrees) of describe's rows, in row order.");
  py::class_<Detector>(module, "Detector",
                       "cylhon detect: Detector(model=None, config=None, method='scan'); model "
                       "None: the shipped model for the recording's Kinect count.")
      .def(py::init<std::optional<std::string>, std::optional<std::string>, std::string>(),
           py::arg("model") = py::none(), py::arg("config") = py::none(),
           py::arg("method") = "scan")
      .def("detect", &Detector::Detect, py::arg("recording"), py::arg("calibration") = py::none(),
           "The people in every frame: a list of (session, frame, x_m, y_m, score, facing_deg, "
           "method), the rows of detections.csv at full precision.")
      .def("detect_csv", &Detector::DetectCsv, py::arg("recording"),
           py::arg("calibration") = py::none(), "detections.csv's text for the recording.")
      .def_property_readonly("model_path", &Detector::model_path,
                             "The model last used ('' before the first detect without a model).")
      .def_property_readonly("method", &Detector::method);
}
