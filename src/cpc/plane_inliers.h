// The inlier count of a plane, RANSAC's inner loop (pcl::SampleConsensusModelPlane's
// countWithinDistance, a third of a frame's time): the same count as PCL's, four points at a time.
//   PlaneInlierCounter counter(&cloud[0].x, cloud.size(), 4);  // pcl::PointXYZ: 4 floats apart
//   size_t inliers = counter.Count(plane, 0.03);               // |a x + b y + c z + d| < 0.03
// PCL's count as Debian builds it (countWithinDistanceStandard: neither SSE4.1 nor AVX) takes one
// point at a time: |(a x + c z) + (b y + d)| in float (Eigen's product of (a, b, c, d) and
// (x, y, z, 1), summed as its SSE reduction sums), then compares it in double with the threshold.
// Count evaluates the same float expression on four points at once from coordinate arrays, and
// "double(distance) < threshold" as "distance <= the largest float below threshold": the same
// count bit for bit, so RANSAC draws, keeps and refines the same planes.
#pragma once

#include <cstddef>
#include <vector>

namespace cylhon {

class PlaneInlierCounter {
 public:
  /// \brief The points (x, y, z) at xyz[i·stride_floats + 0..2], i < count; copied.
  PlaneInlierCounter(const float* xyz, size_t count, size_t stride_floats);

  /// \brief Points with |(a x + c z) + (b y + d)| < threshold, plane = (a, b, c, d), as PCL counts.
  size_t Count(const float* plane, double threshold) const;

 private:
  std::vector<float> x_, y_, z_;  // padded to a multiple of 4
  size_t size_ = 0;
};

}  // namespace cylhon
