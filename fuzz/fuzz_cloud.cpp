// libFuzzer harness: the PointCloud2 -> obstacle point conversion of the ROS planner
// (src/ros/cloud_conversion.hpp, iaco3d::ros1::cloudToPoints). Every layout field of the message
// comes from the input — fields, offsets, datatypes, counts, point_step, row_step, width, height,
// endianness and a data block of any length — and the conversion must either return at most
// width × height points or throw InvalidInput naming the problem; never read out of bounds,
// loop, or allocate without bound.
#include <fuzzer/FuzzedDataProvider.h>
#include <sensor_msgs/PointCloud2.h>

#include "fuzz_common.hpp"
#include "ros/cloud_conversion.hpp"

namespace {

sensor_msgs::PointField fuzzedField(FuzzedDataProvider& in) {
  sensor_msgs::PointField f;
  f.name = in.PickValueInArray<std::string>({"x", "y", "z", "intensity", "", "x"});
  f.offset = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint32_t>(0, 32)
                              : in.ConsumeIntegral<std::uint32_t>();
  f.datatype = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint8_t>(1, 8)
                                : in.ConsumeIntegral<std::uint8_t>();
  f.count = in.ConsumeBool() ? 1 : in.ConsumeIntegral<std::uint32_t>();
  return f;
}

Eigen::Isometry3d fuzzedTransform(FuzzedDataProvider& in) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (in.ConsumeBool()) {
    const double a = in.ConsumeFloatingPointInRange(-3.2, 3.2);
    t.rotate(Eigen::AngleAxisd(a, Eigen::Vector3d(0.3, -0.2, 0.9).normalized()));
    t.pretranslate(Eigen::Vector3d(in.ConsumeFloatingPointInRange(-1e6, 1e6),
                                   in.ConsumeFloatingPointInRange(-1e6, 1e6),
                                   in.ConsumeFloatingPointInRange(-1e4, 1e4)));
  }
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "map";
  const bool plausible = in.ConsumeBool();  // small dimensions, or any 32-bit values
  cloud.height = plausible ? in.ConsumeIntegralInRange<std::uint32_t>(0, 4)
                           : in.ConsumeIntegral<std::uint32_t>();
  cloud.width = plausible ? in.ConsumeIntegralInRange<std::uint32_t>(0, 64)
                          : in.ConsumeIntegral<std::uint32_t>();
  const int nFields = in.ConsumeIntegralInRange(0, 5);
  for (int n = 0; n < nFields; ++n) cloud.fields.push_back(fuzzedField(in));
  cloud.is_bigendian = in.ConsumeBool() && in.ConsumeBool();
  cloud.point_step = plausible ? in.ConsumeIntegralInRange<std::uint32_t>(0, 48)
                               : in.ConsumeIntegral<std::uint32_t>();
  cloud.row_step =
      in.ConsumeBool() ? cloud.point_step * cloud.width : in.ConsumeIntegral<std::uint32_t>();
  cloud.is_dense = in.ConsumeBool();
  const Eigen::Isometry3d t = fuzzedTransform(in);
  const std::vector<std::uint8_t> bytes = in.ConsumeRemainingBytes<std::uint8_t>();
  cloud.data = bytes;
  std::vector<iaco3d::Vec3> points;
  if (!iaco3d::fuzz::cleanly([&] { points = iaco3d::ros1::cloudToPoints(cloud, t); })) return 0;
  iaco3d::fuzz::check(points.size() <= std::uint64_t(cloud.width) * cloud.height,
                      "more points than width × height");
  return 0;
}
