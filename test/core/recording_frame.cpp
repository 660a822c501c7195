// core/recording_frame.hpp: the centre's names, parsed back; an empty frame.
#include <coart/core/recording_frame.hpp>

#include <doctest/doctest.h>

TEST_CASE("centre names parse back; anything else is refused naming the choices") {
  for (coart::Centre c :
       {coart::Centre::automatic, coart::Centre::none, coart::Centre::mean, coart::Centre::rest})
    CHECK(coart::parse_centre(coart::centre_name(c)) == c);
  CHECK(coart::centre_name(coart::Centre::automatic) == "auto");
  CHECK_THROWS_WITH_AS(coart::parse_centre("median"),
                       "coart: normalization: expected auto, none, mean or rest, not 'median'",
                       coart::OptionError);
  // the values are the model file's bytes
  CHECK(static_cast<int>(coart::Centre::mean) == 2);
  CHECK(static_cast<int>(coart::Centre::rest) == 3);
}

TEST_CASE("a frame without offsets is empty (not normalized)") {
  coart::RecordingFrame f;
  CHECK(f.empty());
  CHECK(f.centre == coart::Centre::none);
  f.centre = coart::Centre::mean;
  f.offset = Eigen::VectorXd::Zero(2);
  f.scale = Eigen::VectorXd::Ones(2);
  CHECK_FALSE(f.empty());
}
