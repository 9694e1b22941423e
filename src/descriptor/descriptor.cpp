#include "descriptor/descriptor.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace cylhon {

namespace {

// Octant reduction to t = min/max in [0, 1], then t > tan(π/8) -> u = (t - 1)/(t + 1) (+ π/4), so
// |u| <= tan(π/8) and the Taylor series to u^19 leaves < 5e-10 rad. Selects instead of branches.
inline double Atan2Inline(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swap = ay > ax;
  const double num = swap ? ax : ay, den = swap ? ay : ax;
  if (den == 0) return 0.0;  // the origin, as std::atan2(0, 0)
  const bool big = num > 0.41421356237309503 * den;
  const double u = big ? (num - den) / (num + den) : num / den;
  const double v = -u * u;
  // sum_k v^k / (2k + 1), k = 0..9, by Estrin's scheme (a short dependency chain).
  const double v2 = v * v, v4 = v2 * v2, v8 = v4 * v4;
  const double p01 = 1.0 + v * (1.0 / 3), p23 = 1.0 / 5 + v * (1.0 / 7);
  const double p45 = 1.0 / 9 + v * (1.0 / 11), p67 = 1.0 / 13 + v * (1.0 / 15);
  const double p89 = 1.0 / 17 + v * (1.0 / 19);
  const double series = (p01 + v2 * p23) + v4 * (p45 + v2 * p67) + v8 * p89;
  double angle = u * series + (big ? M_PI / 4 : 0.0);
  angle = swap ? M_PI / 2 - angle : angle;
  angle = x < 0 ? M_PI - angle : angle;
  return y < 0 ? -angle : angle;
}

}  // namespace

double FastAtan2(double y, double x) { return Atan2Inline(y, x); }

CylinderGrid DescriptorOptions::grid() const {
  CylinderGrid grid;
  grid.height_m = height_m;
  grid.radius_m = radius_m;
  grid.radial_cuts = radial_cuts;
  grid.azimuth_cuts = azimuth_cuts;
  grid.axial_cuts = axial_cuts;
  grid.equal_area_rings = equal_area_rings;
  return grid;
}

int DescriptorOptions::faces() const {
  switch (polyhedron) {
    case PolyhedronKind::kTetrahedron:
      return 4;
    case PolyhedronKind::kCube:
      return 6;
    case PolyhedronKind::kOctahedron:
      return 8;
    case PolyhedronKind::kDodecahedron:
      return 12;
    case PolyhedronKind::kIcosahedron:
      return 20;
  }
  return 0;
}

int DescriptorOptions::dimension() const {
  return radial_cuts * azimuth_cuts * axial_cuts * faces();
}

std::string DescriptorOptions::Check() const {
  if (!(height_m > 0 && std::isfinite(height_m)))
    return "height_m: must be a positive number of metres";
  if (!(radius_m > 0 && std::isfinite(radius_m)))
    return "radius_m: must be a positive number of metres";
  if (radial_cuts < 1 || azimuth_cuts < 1 || axial_cuts < 1) {
    return "radial_cuts, azimuth_cuts, axial_cuts: each must be at least 1";
  }
  if (static_cast<long>(radial_cuts) * azimuth_cuts * axial_cuts * faces() > 1000000) {
    return "radial_cuts × azimuth_cuts × axial_cuts × faces: the descriptor would exceed 1e6 "
           "values";
  }
  if (hypotheses < 1) return "hypotheses: must be at least 1";
  if (min_points < 1) return "min_points: must be at least 1";
  return "";
}

const OptionsBinding<DescriptorOptions>& DescriptorOptionsBinding() {
  static const auto* binding = [] {
    using O = DescriptorOptions;
    auto* b = new OptionsBinding<O>(
        "descriptor",
        "Cylindrical histogram of oriented normals (paper §2.2, eq. 5-8); defaults = Table 1");
    b->Real("height_m", &O::height_m, 0.1, 5.0, "cylinder height above the floor (m)")
        .Real("radius_m", &O::radius_m, 0.05, 5.0,
              "cylinder radius around the centroid's vertical (m)")
        .Int("radial_cuts", &O::radial_cuts, 1, 64, "rings (Fig. 4a)")
        .Int("azimuth_cuts", &O::azimuth_cuts, 1, 64, "sectors (Fig. 4b)")
        .Int("axial_cuts", &O::axial_cuts, 1, 64, "sections along the axis (Fig. 4c)")
        .Flag("equal_area_rings", &O::equal_area_rings,
              "ring boundaries at R*sqrt(k/n) (equal area) instead of equal width")
        .Choice("polyhedron", &O::polyhedron,
                {{"tetrahedron", PolyhedronKind::kTetrahedron},
                 {"cube", PolyhedronKind::kCube},
                 {"octahedron", PolyhedronKind::kOctahedron},
                 {"dodecahedron", PolyhedronKind::kDodecahedron},
                 {"icosahedron", PolyhedronKind::kIcosahedron}},
                "orientation bins: 4, 6, 8, 12 or 20 faces (eq. 5)")
        .Flag(
            "klaser_threshold", &O::klaser_threshold,
            "Klaser's neighbour-threshold variant of eq. 5 (subtract the neighbouring-face cosine)")
        .Int("hypotheses", &O::hypotheses, 1, 360,
             "orientation hypotheses: world azimuths 0, 360/N, ... degrees, one row each")
        .Flag("true_front_rows", &O::true_front_rows,
              "add one row per human at its true frontal direction (true_front = 1, for training)")
        .Choice("views", &O::views,
                {{"cpc", DescribeViews::kCpc},
                 {"single", DescribeViews::kSingle},
                 {"all", DescribeViews::kAll}},
                "which candidates to describe: complete point clouds, single Kinect views, or both")
        .Int("min_points", &O::min_points, 1, 100000000,
             "candidates with fewer valid points inside the cylinder are skipped (counted in the "
             "log)")
        .Check([](const O& options) { return options.Check(); });
    return b;
  }();
  return *binding;
}

std::vector<double> HypothesisAngles(const DescriptorOptions& options) {
  std::vector<double> angles_deg;
  for (int k = 0; k < options.hypotheses; ++k) angles_deg.push_back(360.0 * k / options.hypotheses);
  return angles_deg;
}

Eigen::Vector2d CylinderAxisXY(const std::vector<Eigen::Vector3f>& points_in_world,
                               const std::vector<Eigen::Vector3f>& normals_in_world) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int64_t count = 0;
  for (size_t i = 0; i < points_in_world.size(); ++i) {
    if (!points_in_world[i].allFinite()) continue;
    if (i >= normals_in_world.size() || !normals_in_world[i].allFinite()) continue;
    sum += points_in_world[i].head<2>().cast<double>();
    ++count;
  }
  return count > 0 ? Eigen::Vector2d(sum / double(count)) : Eigen::Vector2d::Zero();
}

CylHon::CylHon(const DescriptorOptions& options)
    : options_(options), grid_(options.grid()), polyhedron_(MakePolyhedron(options.polyhedron)) {
  CYLHON_CHECK(options.Check().empty());
  dimension_ = options.dimension();
  CYLHON_CHECK(dimension_ == grid_.blocks() * polyhedron_.faces());
}

PreparedCloud CylHon::Prepare(const std::vector<Eigen::Vector3f>& points_in_world,
                              const std::vector<Eigen::Vector3f>& normals_in_world) const {
  PreparedCloud cloud;
  Prepare(points_in_world, normals_in_world, &cloud);
  return cloud;
}

void CylHon::Prepare(const std::vector<Eigen::Vector3f>& points_in_world,
                     const std::vector<Eigen::Vector3f>& normals_in_world,
                     PreparedCloud* cloud) const {
  CYLHON_CHECK(points_in_world.size() == normals_in_world.size());
  PrepareAt(points_in_world, normals_in_world, CylinderAxisXY(points_in_world, normals_in_world),
            cloud);
}

void CylHon::PrepareAt(const std::vector<Eigen::Vector3f>& points_in_world,
                       const std::vector<Eigen::Vector3f>& normals_in_world,
                       const Eigen::Vector2d& axis_xy, PreparedCloud* cloud) const {
  CYLHON_CHECK(points_in_world.size() == normals_in_world.size());
  cloud->axis_xy = axis_xy;
  cloud->points_inside = cloud->points_outside = cloud->points_invalid = 0;
  const size_t n = points_in_world.size();
  // Sized for every point and trimmed at the end: no reallocation, and a reused cloud keeps its
  // memory.
  cloud->block_base.resize(n);
  cloud->world_sector.resize(n);
  cloud->normals_xyz.resize(3 * n);
  const double sectors = grid_.azimuth_cuts;
  const double sectors_per_rad = 1.0 / grid_.sector_rad();
  const double axis_x = cloud->axis_xy.x(), axis_y = cloud->axis_xy.y();
  const double outer_squared = grid_.radius_m * grid_.radius_m;
  const double rings_per_m = grid_.radial_cuts / grid_.radius_m;
  const double rings_per_m2 = grid_.radial_cuts / outer_squared;
  const double sections_per_m = grid_.axial_cuts / grid_.height_m;
  size_t inside = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& point = points_in_world[i];
    const Eigen::Vector3f& normal = normals_in_world[i];
    if (!point.allFinite() || !normal.allFinite()) {
      ++cloud->points_invalid;
      continue;
    }
    const double dx = double(point.x()) - axis_x;
    const double dy = double(point.y()) - axis_y;
    // CylinderGrid::RadialIndex / AxialIndex with the divisions hoisted out of the loop.
    const double radius_squared = dx * dx + dy * dy;
    const double z = point.z();
    if (!(radius_squared <= outer_squared) || !(z >= 0.0 && z <= grid_.height_m)) {
      ++cloud->points_outside;
      continue;
    }
    const double ring = grid_.equal_area_rings ? radius_squared * rings_per_m2
                                               : std::sqrt(radius_squared) * rings_per_m;
    const int radial = std::min(static_cast<int>(ring), grid_.radial_cuts - 1);
    const int axial = std::min(static_cast<int>(z * sections_per_m), grid_.axial_cuts - 1);
    double sector = Atan2Inline(dy, dx) * sectors_per_rad;  // [-A/2, A/2]
    if (sector < 0) sector += sectors;
    if (sector >= sectors) sector -= sectors;
    cloud->block_base[inside] = grid_.BlockIndex(radial, 0, axial);
    cloud->world_sector[inside] = sector;
    float* normal_out = cloud->normals_xyz.data() + 3 * inside;
    normal_out[0] = normal.x();
    normal_out[1] = normal.y();
    normal_out[2] = normal.z();
    ++inside;
  }
  cloud->points_inside = static_cast<int>(inside);
  cloud->block_base.resize(inside);
  cloud->world_sector.resize(inside);
  cloud->normals_xyz.resize(3 * inside);
}

namespace {

// eq. 5 + 7 for every point: faces_in_world are the polyhedron's face normals rotated by +h, so
// n_world · (Rz(h) n_f) = (Rz(-h) n_world) · n_f, the projection in the cylinder frame. Faces are
// stored x[], y[], z[] so the projections vectorise; bins accumulate in float (a histogram that is
// L1-normalised next: float's 1e-7 relative rounding is far below anything a classifier sees).
template <int kFaces>
void AccumulateBlocks(const PreparedCloud& cloud, const float* faces_in_world, double shift_sectors,
                      int azimuth_cuts, int radial_cuts, bool klaser, float neighbour_cos,
                      float* histogram) {
  const size_t n = cloud.block_base.size();
  const double sectors = azimuth_cuts;
  float face_x[kFaces], face_y[kFaces], face_z[kFaces];
  for (int f = 0; f < kFaces; ++f) {
    face_x[f] = faces_in_world[3 * f];
    face_y[f] = faces_in_world[3 * f + 1];
    face_z[f] = faces_in_world[3 * f + 2];
  }
  const int32_t* block_base = cloud.block_base.data();
  const double* world_sector = cloud.world_sector.data();
  const float* normals = cloud.normals_xyz.data();
  for (size_t i = 0; i < n; ++i) {
    double sector_pos = world_sector[i] - shift_sectors;
    if (sector_pos < 0) sector_pos += sectors;
    const int sector = std::min(static_cast<int>(sector_pos), azimuth_cuts - 1);
    float* bins = histogram + size_t(block_base[i] + sector * radial_cuts) * kFaces;
    const float nx = normals[3 * i], ny = normals[3 * i + 1], nz = normals[3 * i + 2];
    float projection[kFaces];
    for (int f = 0; f < kFaces; ++f) {
      projection[f] = std::max(0.0f, nx * face_x[f] + ny * face_y[f] + nz * face_z[f]);
    }
    if (klaser) {  // see QuantiseNormal
      const float length = std::sqrt(nx * nx + ny * ny + nz * nz);
      const float threshold = neighbour_cos * length;
      float squared = 0;
      for (int f = 0; f < kFaces; ++f) {
        projection[f] = std::max(0.0f, projection[f] - threshold);
        squared += projection[f] * projection[f];
      }
      if (squared > 0) {
        const float scale = length / std::sqrt(squared);
        for (int f = 0; f < kFaces; ++f) projection[f] *= scale;
      }
    }
    for (int f = 0; f < kFaces; ++f) bins[f] += projection[f];
  }
}

}  // namespace

void CylHon::Describe(const PreparedCloud& cloud, double hypothesis_deg, float* descriptor) const {
  const int faces = polyhedron_.faces();
  const double hypothesis_rad = hypothesis_deg * M_PI / 180.0;
  const double cos_h = std::cos(hypothesis_rad);
  const double sin_h = std::sin(hypothesis_rad);
  std::vector<float> faces_in_world(3 * faces);
  for (int f = 0; f < faces; ++f) {
    const Eigen::Vector3f& in_cylinder = polyhedron_.face_normals[f];
    faces_in_world[3 * f] = static_cast<float>(cos_h * in_cylinder.x() - sin_h * in_cylinder.y());
    faces_in_world[3 * f + 1] =
        static_cast<float>(sin_h * in_cylinder.x() + cos_h * in_cylinder.y());
    faces_in_world[3 * f + 2] = in_cylinder.z();
  }
  // Azimuth zero at the hypothesis: shift the world sector position by h in sector units.
  const double sectors = grid_.azimuth_cuts;
  double shift = hypothesis_rad / grid_.sector_rad();
  shift -= sectors * std::floor(shift / sectors);
  if (shift >= sectors) shift = 0;

  thread_local std::vector<float> histogram;  // scratch, reused across calls
  histogram.assign(size_t(dimension_), 0.0f);
  const bool klaser = options_.klaser_threshold && polyhedron_.neighbour_cos > 0;
  const float neighbour_cos = polyhedron_.neighbour_cos;
  const int a = grid_.azimuth_cuts, r = grid_.radial_cuts;
  float* h = histogram.data();
  const float* fw = faces_in_world.data();
  switch (faces) {
    case 4:
      AccumulateBlocks<4>(cloud, fw, shift, a, r, klaser, neighbour_cos, h);
      break;
    case 6:
      AccumulateBlocks<6>(cloud, fw, shift, a, r, klaser, neighbour_cos, h);
      break;
    case 8:
      AccumulateBlocks<8>(cloud, fw, shift, a, r, klaser, neighbour_cos, h);
      break;
    case 12:
      AccumulateBlocks<12>(cloud, fw, shift, a, r, klaser, neighbour_cos, h);
      break;
    case 20:
      AccumulateBlocks<20>(cloud, fw, shift, a, r, klaser, neighbour_cos, h);
      break;
    default:
      CYLHON_CHECK(false);
  }
  // eq. 6: per-block L1 normalisation; an empty block stays all zeros. eq. 8: blocks in order.
  for (int block = 0; block < grid_.blocks(); ++block) {
    const float* bins = h + size_t(block) * faces;
    double sum = 0;
    for (int f = 0; f < faces; ++f) sum += bins[f];
    float* out = descriptor + size_t(block) * faces;
    for (int f = 0; f < faces; ++f) out[f] = sum > 0 ? static_cast<float>(bins[f] / sum) : 0.0f;
  }
}

std::vector<float> CylHon::Describe(const PreparedCloud& cloud, double hypothesis_deg) const {
  std::vector<float> descriptor(static_cast<size_t>(dimension_));
  Describe(cloud, hypothesis_deg, descriptor.data());
  return descriptor;
}

}  // namespace cylhon
