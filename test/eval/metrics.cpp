#include <coart/eval/metrics.hpp>

#include <doctest/doctest.h>

namespace {
Eigen::RowVectorXd row(std::initializer_list<double> v) {
  Eigen::RowVectorXd r(static_cast<Eigen::Index>(v.size()));
  Eigen::Index k = 0;
  for (double x : v) r[k++] = x;
  return r;
}
}  // namespace

TEST_CASE("Aperture::for_channels: ARKit, lip points, FLAME jaw") {
  const std::vector<std::string> arkit = {"jawOpen", "mouthClose", "mouthFunnel"};
  const auto a = coart::Aperture::for_channels(arkit);
  CHECK(a.kind == coart::Aperture::difference);
  CHECK(a.expression == "jawOpen - mouthClose");
  CHECK(a(row({0.5, 0.125, 9})) == 0.375);

  const std::vector<std::string> ema = {"ul.x", "ul.y", "ll.x", "ll.y", "tt.x"};
  const auto e = coart::Aperture::for_channels(ema);
  CHECK(e.kind == coart::Aperture::distance);
  CHECK(e.expression == "dist(ul, ll)");
  CHECK(e(row({0, 0, 3, 4, 9})) == 5);

  // FLAME: jaw.x, only when neither ARKit nor lip channels are there
  const std::vector<std::string> flame = {"expr00", "expr01", "jaw.x", "jaw.y", "jaw.z"};
  const auto f = coart::Aperture::for_channels(flame);
  CHECK(f.kind == coart::Aperture::linear);
  CHECK(f.expression == "jaw.x");
  CHECK(f(row({1, 2, 0.25, 4, 5})) == 0.25);
  CHECK(coart::Aperture::for_channels({"jawOpen", "mouthClose", "jaw.x"}).expression ==
        "jawOpen - mouthClose");

  CHECK_THROWS_WITH_AS(coart::Aperture::for_channels({"expr00"}),
                       doctest::Contains("no jawOpen/mouthClose"), coart::OptionError);
}

TEST_CASE("Aperture::parse: sums and differences with coefficients, dist(a, b)") {
  const std::vector<std::string> ch = {"jawOpen", "mouthClose", "jaw.x", "ul.x",
                                       "ul.y",    "ll.x",       "ll.y"};
  const auto f = row({0.5, 0.25, 2, 0, 0, 3, 4});
  CHECK(coart::Aperture::parse("jawOpen - mouthClose", ch)(f) == 0.25);
  CHECK(coart::Aperture::parse("jawOpen-mouthClose", ch)(f) == 0.25);
  CHECK(coart::Aperture::parse("jaw.x", ch)(f) == 2);
  CHECK(coart::Aperture::parse("-jaw.x", ch)(f) == -2);
  CHECK(coart::Aperture::parse("0.5*jawOpen - 2 mouthClose + jaw.x", ch)(f) == 1.75);
  CHECK(coart::Aperture::parse(" 4 * jaw.x ", ch)(f) == 8);
  const auto d = coart::Aperture::parse("dist(ul, ll)", ch);
  CHECK(d.kind == coart::Aperture::distance);
  CHECK(d(f) == 5);
  CHECK(d.expression == "dist(ul, ll)");

  CHECK_THROWS_WITH_AS(coart::Aperture::parse("jawOpen - mouthOpen", ch),
                       doctest::Contains("aperture 'jawOpen - mouthOpen': no channel 'mouthOpen' "
                                         "(the channels are jawOpen, mouthClose, jaw.x"),
                       coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::Aperture::parse("dist(ul, tt)", ch),
                       doctest::Contains("no channel 'tt.x'"), coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::Aperture::parse("", ch), doctest::Contains("expected a channel name"),
                       coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::Aperture::parse("jawOpen mouthClose", ch),
                       doctest::Contains("expected '+' or '-' at character 9"), coart::OptionError);
  CHECK_THROWS_WITH_AS(coart::Aperture::parse("jawOpen -", ch),
                       doctest::Contains("expected a channel name"), coart::OptionError);
}
