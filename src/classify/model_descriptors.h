// What a model was trained on. A libsvm model file holds support vectors, not the descriptor layout
// that gives each index its meaning: a model trained on 5x4x8 octahedron blocks scores 4x4x8
// icosahedron descriptors without complaint and the numbers are meaningless. So `cylhon train`
// writes `<model>.descriptors` beside the model (the libsvm file stays as svm-predict reads it),
// and `cylhon evaluate` refuses descriptors whose layout differs.
#pragma once

#include <map>
#include <string>

#include "io/stores.h"

namespace cylhon {

/// \brief The keys that fix what each descriptor index means: "dimension", "descriptor" (the kind:
/// "cylinder" for ours, else the global baseline's name) and "descriptor.<key>" for each layout
/// option in the store's `descriptor_options` attribute (height, radius, cuts, polyhedron, ...).
/// Row-set options (hypotheses, true_front_rows, views, min_points) are not part of it: they choose
/// rows, not their meaning (a single-view model scores a one-Kinect recording described with
/// views = cpc).
std::map<std::string, std::string> DescriptorLayout(const DescriptorSet& set);

/// \brief Where `cylhon train` records the layout of the model at `model_path`: beside it, with
/// ".descriptors" appended, after dropping a ".xz" (the compressed `m.svm.xz` keeps the layout
/// file of the `m.svm` it was made from, `m.svm.descriptors`).
std::string ModelLayoutPath(const std::string& model_path);

/// \brief The text of that file: a comment naming `trained_on` and `provenance`, then one
/// "key = value" line per layout key.
std::string FormatModelLayout(const std::map<std::string, std::string>& layout,
                              const std::string& trained_on, const std::string& provenance);

/// \brief Parses FormatModelLayout's text; throws cylhon::Error naming `path` and the line when a
/// line is neither a comment nor "key = value", or when "dimension" is missing.
std::map<std::string, std::string> ParseModelLayout(const std::string& text,
                                                    const std::string& path);

/// \brief Throws cylhon::Error naming `descriptors_path`, the first differing key and both values
/// when `layout` (of the descriptors to score) differs from `model_layout` (read from
/// `model_layout_path`). Row-set keys in `model_layout` (older layout files) are ignored.
void CheckSameLayout(const std::map<std::string, std::string>& layout,
                     const std::map<std::string, std::string>& model_layout,
                     const std::string& descriptors_path, const std::string& model_layout_path);

}  // namespace cylhon
