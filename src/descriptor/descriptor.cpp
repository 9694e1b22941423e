#include "descriptor/descriptor.h"

#include <algorithm>
#include <cmath>
#include <memory>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/error.h"

// The kernels' loops over a template-constant number of face groups, unrolled so the projections
// stay in registers (-O2 does not unroll them by itself).
#if defined(__clang__)
#define CYLHON_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define CYLHON_UNROLL _Pragma("GCC unroll 16")
#else
#define CYLHON_UNROLL
#endif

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

// Prepare's per-point ring, section and world sector (in sector units, [0, azimuth_cuts)) of two
// points at once: with SSE2 the same double operations as Atan2Inline and the former scalar loop,
// lane by lane (selects as and/andnot/or masks), so the same bits.
struct CylinderCoordinates {
  double sectors, sectors_per_rad, rings_per_m, rings_per_m2, sections_per_m;
  bool equal_area_rings;
  int radial_cuts, axial_cuts;
  int block_per_section;  // BlockIndex(0, 0, 1) = azimuth_cuts · radial_cuts

  // BlockIndex(radial, 0, axial) into block_base[0, 2), the world sector into sector[0, 2).
  void Pair(const double* dx, const double* dy, const double* radius_squared, const double* z,
            int32_t* block_base, double* sector) const {
#if defined(__SSE2__)
    const auto select = [](__m128d mask, __m128d if_true, __m128d if_false) {
      return _mm_or_pd(_mm_and_pd(mask, if_true), _mm_andnot_pd(mask, if_false));
    };
    const auto min_int = [](__m128i a, __m128i b) {
      const __m128i a_bigger = _mm_cmpgt_epi32(a, b);
      return _mm_or_si128(_mm_and_si128(a_bigger, b), _mm_andnot_si128(a_bigger, a));
    };
    const __m128d sign = _mm_set1_pd(-0.0);
    const __m128d zero = _mm_setzero_pd();
    const __m128d r2 = _mm_loadu_pd(radius_squared);
    const __m128d ring = equal_area_rings ? _mm_mul_pd(r2, _mm_set1_pd(rings_per_m2))
                                          : _mm_mul_pd(_mm_sqrt_pd(r2), _mm_set1_pd(rings_per_m));
    const __m128i radial = min_int(_mm_cvttpd_epi32(ring), _mm_set1_epi32(radial_cuts - 1));
    const __m128d section = _mm_mul_pd(_mm_loadu_pd(z), _mm_set1_pd(sections_per_m));
    const __m128i axial = min_int(_mm_cvttpd_epi32(section), _mm_set1_epi32(axial_cuts - 1));
    if (block_per_section < (1 << 15) && axial_cuts <= (1 << 15)) {
      // axial · block_per_section + radial: both factors are below 2^15, where pmaddwd's 16-bit
      // product of each lane's low half is the whole product (the high halves are zero).
      _mm_storel_epi64(
          reinterpret_cast<__m128i*>(block_base),
          _mm_add_epi32(_mm_madd_epi16(axial, _mm_set1_epi32(block_per_section)), radial));
    } else {
      alignas(16) int32_t r[4], a[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(r), radial);
      _mm_store_si128(reinterpret_cast<__m128i*>(a), axial);
      for (int j = 0; j < 2; ++j) block_base[j] = a[j] * block_per_section + r[j];
    }
    // Atan2Inline(dy, dx).
    const __m128d x = _mm_loadu_pd(dx), y = _mm_loadu_pd(dy);
    const __m128d ax = _mm_andnot_pd(sign, x), ay = _mm_andnot_pd(sign, y);
    // Where Atan2Inline selects, these forms give the same bits: swap ? ax : ay is min(ax, ay)
    // and swap ? ay : ax is max(ax, ay) (equal values when they tie); subtracting or adding a
    // masked-out +0 leaves a non-negative value as it is.
    const __m128d swap = _mm_cmpgt_pd(ay, ax);
    const __m128d num = _mm_min_pd(ax, ay), den = _mm_max_pd(ax, ay);
    const __m128d origin = _mm_cmpeq_pd(den, zero);
    const __m128d big = _mm_cmpgt_pd(num, _mm_mul_pd(_mm_set1_pd(0.41421356237309503), den));
    const __m128d u =
        _mm_div_pd(_mm_sub_pd(num, _mm_and_pd(big, den)), _mm_add_pd(den, _mm_and_pd(big, num)));
    const __m128d v = _mm_mul_pd(_mm_xor_pd(u, sign), u);
    const __m128d v2 = _mm_mul_pd(v, v), v4 = _mm_mul_pd(v2, v2), v8 = _mm_mul_pd(v4, v4);
    const auto term = [&](double a, double b) {
      return _mm_add_pd(_mm_set1_pd(a), _mm_mul_pd(v, _mm_set1_pd(b)));
    };
    const __m128d p01 = term(1.0, 1.0 / 3), p23 = term(1.0 / 5, 1.0 / 7);
    const __m128d p45 = term(1.0 / 9, 1.0 / 11), p67 = term(1.0 / 13, 1.0 / 15);
    const __m128d p89 = term(1.0 / 17, 1.0 / 19);
    const __m128d series =
        _mm_add_pd(_mm_add_pd(_mm_add_pd(p01, _mm_mul_pd(v2, p23)),
                              _mm_mul_pd(v4, _mm_add_pd(p45, _mm_mul_pd(v2, p67)))),
                   _mm_mul_pd(v8, p89));
    __m128d angle = _mm_add_pd(_mm_mul_pd(u, series), _mm_and_pd(big, _mm_set1_pd(M_PI / 4)));
    angle = select(swap, _mm_sub_pd(_mm_set1_pd(M_PI / 2), angle), angle);
    angle = select(_mm_cmplt_pd(x, zero), _mm_sub_pd(_mm_set1_pd(M_PI), angle), angle);
    angle = _mm_xor_pd(angle, _mm_and_pd(_mm_cmplt_pd(y, zero), sign));  // y < 0: −angle
    angle = _mm_andnot_pd(origin, angle);                                // the origin: 0
    // The sector position, wrapped into [0, sectors) as the scalar code did.
    const __m128d cuts = _mm_set1_pd(sectors);
    __m128d position = _mm_mul_pd(angle, _mm_set1_pd(sectors_per_rad));
    position = select(_mm_cmplt_pd(position, zero), _mm_add_pd(position, cuts), position);
    position = select(_mm_cmpge_pd(position, cuts), _mm_sub_pd(position, cuts), position);
    _mm_storeu_pd(sector, position);
#else
    for (int j = 0; j < 2; ++j) {
      const double ring = equal_area_rings ? radius_squared[j] * rings_per_m2
                                           : std::sqrt(radius_squared[j]) * rings_per_m;
      const int radial = std::min(static_cast<int>(ring), radial_cuts - 1);
      const int axial = std::min(static_cast<int>(z[j] * sections_per_m), axial_cuts - 1);
      block_base[j] = axial * block_per_section + radial;
      double position = Atan2Inline(dy[j], dx[j]) * sectors_per_rad;  // [-A/2, A/2]
      if (position < 0) position += sectors;
      if (position >= sectors) position -= sectors;
      sector[j] = position;
    }
#endif
  }
};

// Eigen's allFinite() of both: x − x is 0 for a finite x and NaN for ±inf and NaN, so the sum of
// the six is NaN unless all six are finite (one test instead of six).
inline bool Finite(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float zero = ((a.x() - a.x()) + (a.y() - a.y())) + ((a.z() - a.z()) + (b.x() - b.x())) +
                     ((b.y() - b.y()) + (b.z() - b.z()));
  return zero == zero;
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
  // The histograms' bin layout (AccumulateAllBlocks): when every face has its exact antipode, one
  // face of each pair in groups of 4, then the antipodes in the same slots; else the faces in
  // order.
  const int faces = polyhedron_.faces();
  std::vector<int> antipode(faces, -1);
  for (int f = 0; f < faces; ++f)
    for (int g = 0; g < faces; ++g)
      if (g != f && polyhedron_.face_normals[g] == -polyhedron_.face_normals[f]) antipode[f] = g;
  paired_ = std::count(antipode.begin(), antipode.end(), -1) == 0;
  bin_of_face_.assign(faces, -1);
  group_faces_.clear();
  if (paired_) {
    for (int f = 0; f < faces; ++f)
      if (f < antipode[f]) group_faces_.push_back(f);
    groups_ = (static_cast<int>(group_faces_.size()) + 3) / 4;
    for (size_t slot = 0; slot < group_faces_.size(); ++slot) {
      bin_of_face_[group_faces_[slot]] = static_cast<int>(slot);
      bin_of_face_[antipode[group_faces_[slot]]] = 4 * groups_ + static_cast<int>(slot);
    }
    bins_per_block_ = 8 * groups_;
  } else {
    for (int f = 0; f < faces; ++f) {
      group_faces_.push_back(f);
      bin_of_face_[f] = f;
    }
    groups_ = (faces + 3) / 4;
    bins_per_block_ = 4 * groups_;
  }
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
  PrepareImpl(points_in_world, normals_in_world, nullptr, cloud);
}

void CylHon::PrepareAt(const std::vector<Eigen::Vector3f>& points_in_world,
                       const std::vector<Eigen::Vector3f>& normals_in_world,
                       const Eigen::Vector2d& axis_xy, PreparedCloud* cloud) const {
  CYLHON_CHECK(points_in_world.size() == normals_in_world.size());
  PrepareImpl(points_in_world, normals_in_world, &axis_xy, cloud);
}

void CylHon::PrepareImpl(const std::vector<Eigen::Vector3f>& points_in_world,
                         const std::vector<Eigen::Vector3f>& normals_in_world,
                         const Eigen::Vector2d* axis_xy, PreparedCloud* cloud) const {
  cloud->points_inside = cloud->points_outside = cloud->points_invalid = 0;
  const size_t n = points_in_world.size();
  // Pass 1: the valid points (finite point and normal), and without `axis_xy` their centroid, as
  // CylinderAxisXY sums it. Pass 2: those inside the cylinder, their offsets from the axis and
  // heights kept in scratch. Pass 3: ring, section and azimuth, two points per SSE2 register
  // (CylinderCoordinates; one spare slot everywhere, as it writes two at a time).
  thread_local std::vector<int32_t> valid;
  valid.resize(n);
  size_t valid_count = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& point = points_in_world[i];
    const Eigen::Vector3f& normal = normals_in_world[i];
#if defined(__SSE2__)
    // Finite with one 4-float load of each (x, y, z and the next point's x, masked off; the last
    // point, whose fourth float lies past the array, takes the scalar test).
    if (i + 1 < n) {
      const __m128 xyz = _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0));
      const __m128 p = _mm_loadu_ps(point.data()), q = _mm_loadu_ps(normal.data());
      const __m128 zeros = _mm_and_ps(_mm_add_ps(_mm_sub_ps(p, p), _mm_sub_ps(q, q)), xyz);
      if (_mm_movemask_ps(_mm_cmpunord_ps(zeros, zeros)) != 0) continue;
    } else if (!Finite(point, normal)) {
      continue;
    }
#else
    if (!Finite(point, normal)) continue;
#endif
    if (axis_xy == nullptr) sum += point.head<2>().cast<double>();
    valid[valid_count++] = static_cast<int32_t>(i);
  }
  cloud->points_invalid = static_cast<int>(n - valid_count);
  if (axis_xy != nullptr) {
    cloud->axis_xy = *axis_xy;
  } else {
    cloud->axis_xy = valid_count > 0 ? Eigen::Vector2d(sum / double(int64_t(valid_count)))
                                     : Eigen::Vector2d::Zero();
  }
  // Sized for every point and trimmed at the end: no reallocation, and a reused cloud keeps its
  // memory.
  cloud->block_base.resize(valid_count + 1);
  cloud->world_sector.resize(valid_count + 1);
  cloud->normals_xyz.resize(3 * valid_count);
  const double axis_x = cloud->axis_xy.x(), axis_y = cloud->axis_xy.y();
  const double outer_squared = grid_.radius_m * grid_.radius_m;
  thread_local std::vector<double> scratch;
  scratch.resize(4 * (valid_count + 1));
  double* const offset_x = scratch.data();
  double* const offset_y = offset_x + (valid_count + 1);
  double* const squared = offset_y + (valid_count + 1);
  double* const height = squared + (valid_count + 1);
  size_t inside = 0;
  for (size_t v = 0; v < valid_count; ++v) {
    const Eigen::Vector3f& point = points_in_world[valid[v]];
    const double dx = double(point.x()) - axis_x;
    const double dy = double(point.y()) - axis_y;
    // CylinderGrid::RadialIndex / AxialIndex with the divisions hoisted out of the loop.
    const double radius_squared = dx * dx + dy * dy;
    const double z = point.z();
    if (!(radius_squared <= outer_squared) || !(z >= 0.0 && z <= grid_.height_m)) continue;
    offset_x[inside] = dx;
    offset_y[inside] = dy;
    squared[inside] = radius_squared;
    height[inside] = z;
    const Eigen::Vector3f& normal = normals_in_world[valid[v]];
    float* normal_out = cloud->normals_xyz.data() + 3 * inside;
    normal_out[0] = normal.x();
    normal_out[1] = normal.y();
    normal_out[2] = normal.z();
    ++inside;
  }
  cloud->points_outside = static_cast<int>(valid_count - inside);
  offset_x[inside] = 1.0;  // the spare slot: a harmless point on the axis's +x side
  offset_y[inside] = squared[inside] = height[inside] = 0.0;
  CylinderCoordinates coordinates;
  coordinates.sectors = grid_.azimuth_cuts;
  coordinates.sectors_per_rad = 1.0 / grid_.sector_rad();
  coordinates.rings_per_m = grid_.radial_cuts / grid_.radius_m;
  coordinates.rings_per_m2 = grid_.radial_cuts / outer_squared;
  coordinates.sections_per_m = grid_.axial_cuts / grid_.height_m;
  coordinates.equal_area_rings = grid_.equal_area_rings;
  coordinates.radial_cuts = grid_.radial_cuts;
  coordinates.axial_cuts = grid_.axial_cuts;
  coordinates.block_per_section = grid_.BlockIndex(0, 0, 1);
  int32_t* block_base = cloud->block_base.data();
  double* world_sector = cloud->world_sector.data();
  for (size_t i = 0; i < inside; i += 2) {
    coordinates.Pair(offset_x + i, offset_y + i, squared + i, height + i, block_base + i,
                     world_sector + i);
  }
  cloud->points_inside = static_cast<int>(inside);
  cloud->block_base.resize(inside);
  cloud->world_sector.resize(inside);
  cloud->normals_xyz.resize(3 * inside);
}

namespace {

// Four floats, one SIMD register where the target has one (SSE2 is x86-64's baseline; no wider
// instruction set is assumed, so the bits do not depend on the machine). Every operation is one
// IEEE single-precision operation per lane, as in the scalar code it replaced, so the histograms
// are bit for bit those of a face-by-face loop in the same order.
#if defined(__SSE2__)
struct Float4 {
  __m128 v;
  static Float4 Load(const float* p) { return {_mm_load_ps(p)}; }  // 16-byte aligned
  static Float4 Splat(float x) { return {_mm_set1_ps(x)}; }
  void Store(float* p) const { _mm_store_ps(p, v); }
  friend Float4 operator+(Float4 a, Float4 b) { return {_mm_add_ps(a.v, b.v)}; }
  friend Float4 operator-(Float4 a, Float4 b) { return {_mm_sub_ps(a.v, b.v)}; }
  friend Float4 operator*(Float4 a, Float4 b) { return {_mm_mul_ps(a.v, b.v)}; }
  Float4 Negated() const { return {_mm_xor_ps(v, _mm_set1_ps(-0.0f))}; }
  // std::max(0.0f, x) = (0 < x) ? x : +0, and maxps(x, 0) = (x > 0) ? x : +0: the same.
  Float4 PositivePart() const { return {_mm_max_ps(v, _mm_setzero_ps())}; }
};
#else
struct Float4 {
  float v[4];
  static Float4 Load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
  static Float4 Splat(float x) { return {{x, x, x, x}}; }
  void Store(float* p) const { std::copy(v, v + 4, p); }
  template <typename Op>
  static Float4 Lanes(Float4 a, Float4 b, Op op) {
    return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
  }
  friend Float4 operator+(Float4 a, Float4 b) {
    return Lanes(a, b, [](float x, float y) { return x + y; });
  }
  friend Float4 operator-(Float4 a, Float4 b) {
    return Lanes(a, b, [](float x, float y) { return x - y; });
  }
  friend Float4 operator*(Float4 a, Float4 b) {
    return Lanes(a, b, [](float x, float y) { return x * y; });
  }
  Float4 Negated() const {
    return Lanes(*this, *this, [](float x, float) { return -x; });
  }
  Float4 PositivePart() const {
    return Lanes(*this, *this, [](float x, float) { return std::max(0.0f, x); });
  }
};
#endif

// What AccumulateAllBlocks needs besides the cloud (see CylHon::DescribeAll).
struct KernelArgs {
  const float* faces;             // per hypothesis kGroups × {x[4], y[4], z[4]}, 16-byte aligned
  const double* shifts;           // per hypothesis (at most kChunk), then one 0
  const int32_t* sector_offsets;  // [k · azimuth_cuts + sector]: where hypothesis k's sector starts
  const int32_t* hypothesis_offsets;  // [k]: where hypothesis k's histogram starts, then one 0
  int32_t sector_stride;              // floats from one sector's blocks to the next's
  bool small_grid;  // azimuth_cuts and sector_stride below 2^15 (OffsetsOf's pmaddwd)
  int hypotheses;
  int azimuth_cuts;
  int face_count;
  const int* bin_of_face;  // a face's bin within a block of the histograms
  float neighbour_cos;
};

// The hypotheses' sectors of one point (at most kChunk): sector_pos = world sector − shift, plus
// azimuth_cuts when negative, then min(int(sector_pos), azimuth_cuts − 1), the former per-point
// expression. With SSE2 two hypotheses per register: pos + (mask & A) adds +0 where the scalar
// code added nothing (the integer part is the same), and as sector_pos <= A, min(s, A − 1) is
// s − (s == A).
constexpr int kChunk = 8;
inline void SectorsOf(double sector_of_world, const double* shifts, int count, int azimuth_cuts,
                      int32_t* sectors) {
#if defined(__SSE2__)
  const __m128d world = _mm_set1_pd(sector_of_world);
  const __m128d cuts = _mm_set1_pd(azimuth_cuts);
  const __m128i cuts_int = _mm_set1_epi32(azimuth_cuts);
  for (int k = 0; k < count; k += 2) {
    __m128d pos = _mm_sub_pd(world, _mm_loadu_pd(shifts + k));
    pos = _mm_add_pd(pos, _mm_and_pd(_mm_cmplt_pd(pos, _mm_setzero_pd()), cuts));
    __m128i sector = _mm_cvttpd_epi32(pos);
    sector = _mm_add_epi32(sector, _mm_cmpeq_epi32(sector, cuts_int));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(sectors + k), sector);
  }
#else
  for (int k = 0; k < count; ++k) {
    double sector_pos = sector_of_world - shifts[k];
    if (sector_pos < 0) sector_pos += azimuth_cuts;
    sectors[k] = std::min(static_cast<int>(sector_pos), azimuth_cuts - 1);
  }
#endif
}

// Where each hypothesis' bins of one point lie from the point's block_base bins: the hypothesis'
// histogram plus its sector (SectorsOf) times sector_stride. With SSE2 and a small grid the
// product is pmaddwd's (both factors below 2^15, the high halves zero), two hypotheses at once;
// else the table sector_offsets.
inline void OffsetsOf(double sector_of_world, const KernelArgs& args, int count, int32_t* offsets) {
#if defined(__SSE2__)
  if (args.small_grid) {
    const __m128d world = _mm_set1_pd(sector_of_world);
    const __m128d cuts = _mm_set1_pd(args.azimuth_cuts);
    const __m128i cuts_int = _mm_set1_epi32(args.azimuth_cuts);
    const __m128i stride = _mm_set1_epi32(args.sector_stride);
    for (int k = 0; k < count; k += 2) {
      __m128d pos = _mm_sub_pd(world, _mm_loadu_pd(args.shifts + k));
      pos = _mm_add_pd(pos, _mm_and_pd(_mm_cmplt_pd(pos, _mm_setzero_pd()), cuts));
      __m128i sector = _mm_cvttpd_epi32(pos);
      sector = _mm_add_epi32(sector, _mm_cmpeq_epi32(sector, cuts_int));
      const __m128i offset = _mm_add_epi32(
          _mm_madd_epi16(sector, stride),
          _mm_loadl_epi64(reinterpret_cast<const __m128i*>(args.hypothesis_offsets + k)));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(offsets + k), offset);
    }
    return;
  }
#endif
  alignas(16) int32_t sectors[kChunk];
  SectorsOf(sector_of_world, args.shifts, count, args.azimuth_cuts, sectors);
  for (int k = 0; k < count; ++k)
    offsets[k] = args.sector_offsets[k * args.azimuth_cuts + sectors[k]];
}

// eq. 5 + 7 for every point and every hypothesis in one pass (a point's data is read once; the
// hypotheses' histograms are small enough to stay in cache together). For hypothesis k the faces
// are the polyhedron's face normals rotated by +h_k, 4 per group as x[4] y[4] z[4], zero past the
// last: n_world · (Rz(h) n_f) = (Rz(-h) n_world) · n_f, the projection in the cylinder frame,
// computed as (nx fx + ny fy) + nz fz like the former scalar code. kPaired (every face has its
// antipode, all but the tetrahedron): the groups hold one face of each pair and the antipode's
// projection is the exact negation (its rotated normal is the exact negation, and IEEE rounding
// is symmetric), so a block keeps the first faces' bins, then their antipodes' (bin_of_face).
// Padding bins add zeros and are dropped by the normalisation. The bins accumulate in float (a
// histogram that is L1-normalised next: float's 1e-7 relative rounding is far below anything a
// classifier sees), each bin's sum in point order, as before.
// kHypotheses > 0: exactly that many hypotheses (the default 4), the loop over them unrolled and
// their rotated faces held in registers; 0: args.hypotheses, read from memory.
template <int kGroups, bool kPaired, bool kKlaser, int kHypotheses>
void AccumulateAllBlocks(const PreparedCloud& cloud, const KernelArgs& args, float* histograms) {
  constexpr int kFaceFloats = 12 * kGroups;
  constexpr int kPadded = (kPaired ? 8 : 4) * kGroups;
  constexpr int kHeld = kHypotheses > 0 ? kHypotheses : 1;
  const int hypotheses = kHypotheses > 0 ? kHypotheses : args.hypotheses;
  const size_t n = cloud.block_base.size();
  const int32_t* block_base = cloud.block_base.data();
  const double* world_sector = cloud.world_sector.data();
  const float* normals = cloud.normals_xyz.data();
  // The faces' x and y parts (z is the same for every hypothesis), held when kHypotheses > 0:
  // locals, so the compiler need not reload them after each histogram store.
  Float4 face_x[kHeld][kGroups], face_y[kHeld][kGroups], face_z[kGroups];
  CYLHON_UNROLL
  for (int g = 0; g < kGroups; ++g) face_z[g] = Float4::Load(args.faces + 12 * g + 8);
  if (kHypotheses > 0) {
    CYLHON_UNROLL
    for (int k = 0; k < kHeld; ++k) {
      CYLHON_UNROLL
      for (int g = 0; g < kGroups; ++g) {
        face_x[k][g] = Float4::Load(args.faces + k * kFaceFloats + 12 * g);
        face_y[k][g] = Float4::Load(args.faces + k * kFaceFloats + 12 * g + 4);
      }
    }
  }
  alignas(16) int32_t offsets[kChunk];
  for (size_t i = 0; i < n; ++i) {
    const float nx = normals[3 * i], ny = normals[3 * i + 1], nz = normals[3 * i + 2];
    const Float4 x = Float4::Splat(nx), y = Float4::Splat(ny), z = Float4::Splat(nz);
    float length = 0, threshold = 0;
    if (kKlaser) {  // see QuantiseNormal
      length = std::sqrt(nx * nx + ny * ny + nz * nz);
      threshold = args.neighbour_cos * length;
    }
    // A hypothesis turns the faces about z, so nz · fz is the same product for every hypothesis.
    Float4 z_part[kGroups];
    CYLHON_UNROLL
    for (int g = 0; g < kGroups; ++g) z_part[g] = z * face_z[g];
    float* const point_bins = histograms + size_t(block_base[i]) * kPadded;
    OffsetsOf(world_sector[i], args, hypotheses, offsets);
    CYLHON_UNROLL
    for (int k = 0; k < hypotheses; ++k) {
      float* bins = point_bins + offsets[k];
      const float* face = args.faces + size_t(k) * kFaceFloats;
      Float4 projection[kPaired ? 2 * kGroups : kGroups];
      CYLHON_UNROLL
      for (int g = 0; g < kGroups; ++g) {
        const Float4 fx = kHypotheses > 0 ? face_x[k][g] : Float4::Load(face + 12 * g);
        const Float4 fy = kHypotheses > 0 ? face_y[k][g] : Float4::Load(face + 12 * g + 4);
        const Float4 dot = x * fx + y * fy + z_part[g];
        projection[g] = dot.PositivePart();
        if (kPaired) projection[kGroups + g] = dot.Negated().PositivePart();
      }
      if (kKlaser) {
        constexpr int kVectors = kPaired ? 2 * kGroups : kGroups;
        const Float4 t = Float4::Splat(threshold);
        alignas(16) float p[kPadded];
        CYLHON_UNROLL
        for (int v = 0; v < kVectors; ++v) {
          projection[v] = (projection[v] - t).PositivePart();
          projection[v].Store(p + 4 * v);
        }
        // The squared length in face order (a float sum's bits depend on its order).
        float squared = 0;
        for (int f = 0; f < args.face_count; ++f) {
          const float q = p[args.bin_of_face[f]];
          squared += q * q;
        }
        if (squared > 0) {
          const Float4 scale = Float4::Splat(length / std::sqrt(squared));
          CYLHON_UNROLL
          for (int v = 0; v < kVectors; ++v) projection[v] = projection[v] * scale;
        }
      }
      CYLHON_UNROLL
      for (int g = 0; g < (kPaired ? 2 * kGroups : kGroups); ++g) {
        (Float4::Load(bins + 4 * g) + projection[g]).Store(bins + 4 * g);
      }
    }
  }
}

template <int kGroups, bool kPaired>
void AccumulateAllBlocks(bool klaser, const PreparedCloud& cloud, const KernelArgs& args,
                         float* histograms) {
  if (klaser) {
    AccumulateAllBlocks<kGroups, kPaired, true, 0>(cloud, args, histograms);
  } else if (args.hypotheses == 4) {
    AccumulateAllBlocks<kGroups, kPaired, false, 4>(cloud, args, histograms);
  } else {
    AccumulateAllBlocks<kGroups, kPaired, false, 0>(cloud, args, histograms);
  }
}

// 16-byte aligned scratch (the kernel's aligned loads), reused across calls.
template <typename T>
T* AlignedScratch(std::vector<T>* buffer, size_t count) {
  buffer->assign(count + 16 / sizeof(T), T(0));
  void* begin = buffer->data();
  size_t space = buffer->size() * sizeof(T);
  return static_cast<T*>(std::align(16, count * sizeof(T), begin, space));
}

}  // namespace

void CylHon::Describe(const PreparedCloud& cloud, double hypothesis_deg, float* descriptor) const {
  DescribeChunk(cloud, &hypothesis_deg, 1, descriptor);
}

void CylHon::DescribeAll(const PreparedCloud& cloud, const std::vector<double>& hypotheses_deg,
                         float* descriptors) const {
  // kChunk hypotheses per pass over the points, so their histograms stay in cache together.
  for (size_t first = 0; first < hypotheses_deg.size(); first += kChunk) {
    const size_t count = std::min<size_t>(kChunk, hypotheses_deg.size() - first);
    DescribeChunk(cloud, hypotheses_deg.data() + first, static_cast<int>(count),
                  descriptors + first * size_t(dimension_));
  }
}

void CylHon::DescribeChunk(const PreparedCloud& cloud, const double* hypotheses_deg, int hypotheses,
                           float* descriptors) const {
  const int faces = polyhedron_.faces();
  const int azimuth_cuts = grid_.azimuth_cuts;
  const double sectors = azimuth_cuts;
  const int face_floats = 12 * groups_;
  // Scratch reused across calls: the rotated faces, one histogram (bins_per_block_ per block) per
  // hypothesis.
  thread_local std::vector<float> face_buffer, histogram_buffer;
  float* faces_in_world = AlignedScratch(&face_buffer, size_t(hypotheses) * face_floats);
  double shifts[kChunk + 1] = {};
  const size_t histogram_floats = size_t(grid_.blocks()) * bins_per_block_;
  thread_local std::vector<int32_t> sector_offsets;
  sector_offsets.resize(size_t(hypotheses) * azimuth_cuts);
  for (int k = 0; k < hypotheses; ++k) {
    const double hypothesis_rad = hypotheses_deg[k] * M_PI / 180.0;
    const double cos_h = std::cos(hypothesis_rad);
    const double sin_h = std::sin(hypothesis_rad);
    float* out = faces_in_world + size_t(k) * face_floats;
    for (size_t slot = 0; slot < group_faces_.size(); ++slot) {
      const Eigen::Vector3f& in_cylinder = polyhedron_.face_normals[group_faces_[slot]];
      float* group = out + 12 * (slot / 4);
      group[slot % 4] = static_cast<float>(cos_h * in_cylinder.x() - sin_h * in_cylinder.y());
      group[4 + slot % 4] = static_cast<float>(sin_h * in_cylinder.x() + cos_h * in_cylinder.y());
      group[8 + slot % 4] = in_cylinder.z();
    }
    // Azimuth zero at the hypothesis: shift the world sector position by h in sector units.
    double shift = hypothesis_rad / grid_.sector_rad();
    shift -= sectors * std::floor(shift / sectors);
    if (shift >= sectors) shift = 0;
    shifts[k] = shift;
    for (int sector = 0; sector < azimuth_cuts; ++sector) {
      sector_offsets[size_t(k) * azimuth_cuts + sector] = static_cast<int32_t>(
          k * histogram_floats + size_t(sector) * grid_.radial_cuts * bins_per_block_);
    }
  }
  float* h = AlignedScratch(&histogram_buffer, histogram_floats * hypotheses);
  KernelArgs args;
  args.faces = faces_in_world;
  args.shifts = shifts;
  args.sector_offsets = sector_offsets.data();
  int32_t hypothesis_offsets[kChunk + 1] = {};
  for (int k = 0; k < hypotheses; ++k)
    hypothesis_offsets[k] = static_cast<int32_t>(k * histogram_floats);
  args.hypothesis_offsets = hypothesis_offsets;
  const size_t sector_stride = size_t(grid_.radial_cuts) * bins_per_block_;
  args.sector_stride = static_cast<int32_t>(sector_stride);
  args.small_grid = azimuth_cuts < (1 << 15) && sector_stride < (1 << 15);
  args.hypotheses = hypotheses;
  args.azimuth_cuts = azimuth_cuts;
  args.face_count = faces;
  args.bin_of_face = bin_of_face_.data();
  args.neighbour_cos = polyhedron_.neighbour_cos;
  const bool klaser = options_.klaser_threshold && polyhedron_.neighbour_cos > 0;
  switch ((paired_ ? 10 : 0) + groups_) {
    case 1:
      AccumulateAllBlocks<1, false>(klaser, cloud, args, h);
      break;
    case 2:
      AccumulateAllBlocks<2, false>(klaser, cloud, args, h);
      break;
    case 3:
      AccumulateAllBlocks<3, false>(klaser, cloud, args, h);
      break;
    case 5:
      AccumulateAllBlocks<5, false>(klaser, cloud, args, h);
      break;
    case 11:
      AccumulateAllBlocks<1, true>(klaser, cloud, args, h);
      break;
    case 12:
      AccumulateAllBlocks<2, true>(klaser, cloud, args, h);
      break;
    case 13:
      AccumulateAllBlocks<3, true>(klaser, cloud, args, h);
      break;
    default:
      CYLHON_CHECK(false);
  }
  // eq. 6: per-block L1 normalisation in face order; an empty block stays all zeros. eq. 8: blocks
  // in order.
  const int* bin_of_face = bin_of_face_.data();
  for (int k = 0; k < hypotheses; ++k) {
    const float* histogram = h + k * histogram_floats;
    float* descriptor = descriptors + size_t(k) * dimension_;
    for (int block = 0; block < grid_.blocks(); ++block) {
      const float* bins = histogram + size_t(block) * bins_per_block_;
      double sum = 0;
      for (int f = 0; f < faces; ++f) sum += bins[bin_of_face[f]];
      float* out = descriptor + size_t(block) * faces;
      for (int f = 0; f < faces; ++f)
        out[f] = sum > 0 ? static_cast<float>(bins[bin_of_face[f]] / sum) : 0.0f;
    }
  }
}

std::vector<float> CylHon::Describe(const PreparedCloud& cloud, double hypothesis_deg) const {
  std::vector<float> descriptor(static_cast<size_t>(dimension_));
  Describe(cloud, hypothesis_deg, descriptor.data());
  return descriptor;
}

}  // namespace cylhon
