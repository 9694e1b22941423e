// The detectors that ship in models/ (written by `make reproduce`, described in models/README.md),
// so `cylhon detect` finds people without training first: one trained on the complete point clouds
// of `train` for recordings of several Kinects, one trained on its single views (the Kinects
// pooled) for recordings of one Kinect — a model of one kind scores the other kind of cloud badly
// (on the one-Kinect five_people.pcd the complete-cloud model scores every person below 0.12).
#pragma once

#include <string>

namespace cylhon {

/// \brief Which shipped detector a recording uses.
enum class DefaultModelKind {
  kCompleteCloud,  // 2 or more Kinects: trained on complete point clouds (descriptor.views = cpc)
  kSingleView,     // 1 Kinect: trained on single Kinect views (descriptor.views = single)
};

/// \brief kSingleView for one Kinect, kCompleteCloud for more.
DefaultModelKind DefaultModelFor(int kinect_count);
/// \brief "complete-cloud" or "single-view".
std::string DefaultModelKindName(DefaultModelKind kind);
/// \brief The shipped file's name: "cpc.svm.xz" or "spc.svm.xz" (the layout files beside them are
/// cpc.svm.descriptors and spc.svm.descriptors).
std::string DefaultModelFileName(DefaultModelKind kind);

/// \brief Where the shipped models are read from: $CYLHON_MODELS_DIR when set and not empty; else
/// models/ of the source tree this cylhon was built from when that folder exists; else models/ one
/// level above the executable's folder when that exists (a build folder moved with its checkout);
/// else the source tree's models/ (which then does not exist).
std::string DefaultModelsDir();

/// \brief The shipped model for a recording of `kinect_count` Kinects: DIR/<file name>, or DIR/
/// without the ".xz" (an uncompressed model put there by hand). Throws cylhon::Error naming the
/// expected path (the .xz one) when neither exists.
std::string FindDefaultModel(int kinect_count);

}  // namespace cylhon
