#include <coart/prep/rigid_normalize.hpp>

#include <doctest/doctest.h>

#include <random>

TEST_CASE("a rigidly moved copy of a marker track normalizes back to the original") {
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  const std::vector<std::string> names{"Nose", "LEye", "REye", "ULip", "LLip", "LCorner"};
  coart::MotionTrack t;
  for (const auto& n : names)
    for (const char* a : {".x", ".y", ".z"}) t.channels.push_back(n + a);
  const int frames = 50;
  Eigen::Matrix<double, 6, 3> face;
  face << 0, 0, 0, -3, 4, -2, 3, 4, -2, 0, -2, 1, 0, -4, 1, -2, -3, 0.5;
  t.values.resize(frames, 18);
  for (int f = 0; f < frames; ++f) {
    t.times.push_back(f / 100.0);
    Eigen::Matrix<double, 6, 3> p = face;
    p.row(4) += Eigen::RowVector3d(0, -0.5 * std::sin(f * 0.3), 0);  // the jaw moves
    p.row(5) += Eigen::RowVector3d(0.2 * g(rng), 0, 0);
    for (int k = 0; k < 6; ++k) t.values.row(f).segment<3>(3 * k) = p.row(k);
  }
  coart::MotionTrack moved = t;
  for (int f = 1; f < frames; ++f) {  // frame 0, the reference, stays as it is
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.3 * g(rng), Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d s(10 * g(rng), 10 * g(rng), 10 * g(rng));
    for (int k = 0; k < 6; ++k)
      moved.values.row(f).segment<3>(3 * k) =
          (r * t.values.row(f).segment<3>(3 * k).transpose() + s).transpose();
  }
  coart::RigidOptions o{"Nose", {"Nose", "LEye", "REye"}, 0, "ULip", "LLip"};
  const auto a = coart::rigid_normalize(moved, o);
  CHECK(a.max_residual < 1e-9);
  CHECK((a.track.values - t.values).cwiseAbs().maxCoeff() <
        1e-9);  // reference 0 is the original pose

  o.reference = -1;  // choose the neutral closed-mouth frame
  const auto b = coart::rigid_normalize(moved, o);
  CHECK(b.reference >= 0);
  CHECK_THROWS_AS(coart::rigid_normalize(moved, {"Chin", {"Nose", "LEye", "REye"}, -1, "", ""}),
                  coart::OptionError);
}
