// The dense cylinder scan (paper §4: "the cylinder will scan across the scene at all positions and
// conventional non-maximum suppression will be run on the output"): after floor/wall removal, a
// grid on the floor over the occupied area, the descriptor's cylinder at each cell centre with
// every orientation hypothesis, a score per cell (the best hypothesis), and the local maxima kept
// by non-maximum suppression on the floor plane.
//
// Cost: the points are binned once by floor cell (FloorGrid); each scanned cell gathers only the
// cells its cylinder overlaps, and a summed-area table of the cell counts skips cells whose
// cylinder cannot hold min_points before any point is touched.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/config.h"
#include "descriptor/descriptor.h"

namespace cylhon {

/// \brief [scan]: the floor grid and the non-maximum suppression.
struct ScanOptions {
  double grid_step_m = 0.1;    // floor grid cell edge; the cylinder's axis goes through each centre
  double area_margin_m = 0.3;  // cells scanned reach this far beyond the points' floor extent
  int min_points = 100;        // a cell whose cylinder holds fewer valid points is not scored
  double min_score = 0.5;      // a cell scoring lower is no detection (P(human) or its logistic)
  double nms_radius_m = 0.4;   // a detection suppresses weaker cells within this floor distance
  bool clusters_nms = true;    // --method clusters: the same suppression over the candidates, so
                               // a person that falls apart into fragments is one detection
  double first_pass_min_score = 0.1;  // with a first-pass model (detect --first-pass): the full
                                      // model scores only the cells it gives at least this
  double pcl_min_confidence = -1.5;   // --method pcl-people: PCL's HOG + SVM confidence kept
  /// \brief Cross-field validation: "" when fine, else what is wrong naming the key(s).
  std::string Check() const;
};
const OptionsBinding<ScanOptions>& ScanOptionsBinding();

/// \brief The points of a cloud binned once by floor cell (world x, y; cells of edge step_m whose
/// corners are multiples of step_m, so the grid does not move with the data).
class FloorGrid {
 public:
  /// \brief Bins the finite points; the grid covers their floor extent grown by margin_m.
  FloorGrid(const std::vector<Eigen::Vector3f>& points_in_world, double step_m,
            double margin_m = 0);

  int columns() const { return columns_; }  // along x
  int rows() const { return rows_; }        // along y
  size_t cells() const { return size_t(columns_) * size_t(rows_); }
  double step_m() const { return step_m_; }
  /// \brief The world (x, y) of cell (column, row)'s centre.
  Eigen::Vector2d CellCentre(int column, int row) const;
  /// \brief How many points cell (column, row) holds (0 outside the grid).
  int CellCount(int column, int row) const;
  /// \brief The points binned in cell (column, row), in input order.
  std::vector<int> CellPoints(int column, int row) const;
  /// \brief An upper bound of the points within radius_m of centre_xy: the count of the square of
  /// cells overlapping that disc (summed-area table, O(1)).
  int CountNear(const Eigen::Vector2d& centre_xy, double radius_m) const;
  /// \brief Appends to `indices` the points within radius_m (floor distance) of centre_xy, visiting
  /// only the cells the disc overlaps (row by row, each cell's points in input order).
  void PointsWithin(const Eigen::Vector2d& centre_xy, double radius_m,
                    std::vector<int>* indices) const;

 private:
  void CellRange(const Eigen::Vector2d& centre_xy, double radius_m, int* c0, int* c1, int* r0,
                 int* r1) const;
  const std::vector<Eigen::Vector3f>* points_ = nullptr;
  double step_m_ = 0;
  long long first_column_ = 0;  // world cell index of column 0 (x = first_column_ * step_m_)
  long long first_row_ = 0;
  int columns_ = 0;
  int rows_ = 0;
  std::vector<int> cell_start_;  // cells() + 1 offsets into point_of_slot_
  std::vector<int> point_of_slot_;
  std::vector<int> summed_;  // (columns + 1) × (rows + 1) summed-area table of the counts
};

/// \brief A scored place on the floor: a cell of the scan, or a detection.
struct Detection {
  double x_m = 0;  // floor position, world frame
  double y_m = 0;
  double score = 0;       // the best hypothesis's score
  double facing_deg = 0;  // that hypothesis: world azimuth of the front about +z
  int points = 0;         // valid points inside the cylinder
};

/// \brief Greedy non-maximum suppression on the floor: the cells sorted by score (ties by x, then
/// y, so the result does not depend on the input order), each kept when it scores at least
/// min_score and no kept one lies within radius_m.
std::vector<Detection> SuppressNonMaxima(std::vector<Detection> cells, double radius_m,
                                         double min_score);

/// \brief One cylinder's hypotheses scored (scores[k] for hypotheses_deg[k]): the best one, where
/// it beats detection->score, becomes its score and facing_deg.
void KeepBestHypothesis(const double* scores, const std::vector<double>& hypotheses_deg,
                        Detection* detection);

/// \brief Scores one descriptor row of `dimension` floats; higher is more human.
using CylinderScorer = std::function<double(const float* row, int dimension)>;
/// \brief Scores `count` rows of `dimension` floats each (rows + r · dimension) into
/// scores[0 .. count), as a CylinderScorer would one by one; e.g. SvmModel::Scores, which scores
/// an RBF model's rows as one matrix product (a cell's hypotheses, several cells together).
using CylinderBatchScorer =
    std::function<void(const float* rows, int count, int dimension, double* scores)>;
/// \brief `scorer` called row by row (empty when `scorer` is).
CylinderBatchScorer RowByRow(CylinderScorer scorer);

/// \brief A first pass (an RBF model with hundreds of support vectors is slow per cell):
/// `cheap` scores every row, and only the rows it gives at least `min_cheap_score` go to `full`;
/// the others score −∞ (never a detection, whatever min_score). `full_calls` (optional) counts the
/// rows `full` scored. E.g. cheap = a linear SVM (one dot product), full = the RBF model.
CylinderScorer FirstPassScorer(CylinderScorer cheap, double min_cheap_score, CylinderScorer full,
                               std::atomic<size_t>* full_calls = nullptr);
/// \brief The same for batches: `cheap` scores the whole batch, `full` one batch of the rows it
/// passes (in their order).
CylinderBatchScorer FirstPassScorer(CylinderBatchScorer cheap, double min_cheap_score,
                                    CylinderBatchScorer full,
                                    std::atomic<size_t>* full_calls = nullptr);

/// \brief What one scan did.
struct ScanStats {
  size_t points = 0;           // finite points of the cloud
  size_t grid_cells = 0;       // cells of the floor grid
  size_t scored_cells = 0;     // cells whose cylinder held min_points and were described
  size_t points_gathered = 0;  // points visited by the scored cells' gathers (not cells × points)
};

/// \brief Scores every grid cell whose cylinder (descriptor options: radius, height, cuts) holds at
/// least min_points valid points, with every hypothesis of `descriptor`, and returns every scored
/// cell (sorted by x then y). Points and normals: world frame, floor z = 0, same length. The result
/// does not depend on the order of the points (they are put in a canonical order first).
/// The cells' rows are scored in batches of up to kScanCellsPerBatch cells (every hypothesis of
/// each), in the grid's order, so the batches do not depend on anything but the cloud.
std::vector<Detection> ScoreFloorGrid(const std::vector<Eigen::Vector3f>& points_in_world,
                                      const std::vector<Eigen::Vector3f>& normals_in_world,
                                      const DescriptorOptions& descriptor, const ScanOptions& scan,
                                      const CylinderBatchScorer& scorer,
                                      ScanStats* stats = nullptr);
std::vector<Detection> ScoreFloorGrid(const std::vector<Eigen::Vector3f>& points_in_world,
                                      const std::vector<Eigen::Vector3f>& normals_in_world,
                                      const DescriptorOptions& descriptor, const ScanOptions& scan,
                                      const CylinderScorer& scorer, ScanStats* stats = nullptr);
/// \brief Cells per scoring batch: 16 cells × 4 hypotheses = 64 rows, where an RBF model's matrix
/// product reads its support vectors once for all of them.
constexpr int kScanCellsPerBatch = 16;

/// \brief ScoreFloorGrid then SuppressNonMaxima: the people found in one frame.
std::vector<Detection> ScanCloud(const std::vector<Eigen::Vector3f>& points_in_world,
                                 const std::vector<Eigen::Vector3f>& normals_in_world,
                                 const DescriptorOptions& descriptor, const ScanOptions& scan,
                                 const CylinderBatchScorer& scorer, ScanStats* stats = nullptr);
std::vector<Detection> ScanCloud(const std::vector<Eigen::Vector3f>& points_in_world,
                                 const std::vector<Eigen::Vector3f>& normals_in_world,
                                 const DescriptorOptions& descriptor, const ScanOptions& scan,
                                 const CylinderScorer& scorer, ScanStats* stats = nullptr);

}  // namespace cylhon
